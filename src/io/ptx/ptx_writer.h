#pragma once
// PTX writer: docs/formats.md, "PTX". Writes panoramic maps of a dataset as the scans of one PTX
// file, the way a Leica scanner exports them: per scan the header (columns, rows, scanner
// position, axes, the 4x4 registration with its translation in the last line) and then every
// pixel, column by column, as "x y z i r g b" (or "x y z i" without colour) in the scan's own
// frame; invalid pixels are "0 0 0 0.5 0 0 0". readPtx reads the file back into the same maps and
// points (coordinates to the written precision).
//
// Atomic: the file is complete or the previous one is left as it was.

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::io {

struct PtxWriteOptions {
  std::vector<std::size_t> maps;  // which of dataset.maps, in order; empty: all
  int coordinateDecimals = 6;     // metres: 6 is a micrometre, as Leica's exports
  core::ProgressSink* progress = nullptr;
};

[[nodiscard]] core::Status writePtx(const std::string& path, const core::Dataset& dataset,
                                    const PtxWriteOptions& options = {});

}  // namespace pcan::io
