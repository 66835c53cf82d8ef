#pragma once
// PTX reader: docs/formats.md, "PTX".
//
// Reads one or many PTX files, each holding one or more scans. Every scan becomes a PanoramicMap and
// its valid points join the one PointCloud, registered into the global frame by the scan's 4x4
// matrix (computed in double, stored as offsets from an origin at the first valid point, rounded).
// Point ids follow file order (column by column), which is also a good spatial order.
//
// Per scan: columns, rows, scanner position, 3 axes, the 4x4 matrix (its last row holds the
// translation), then columns x rows point lines; point k is column k / rows, row k mod rows. A line
// is "x y z", "x y z i", "x y z r g b" or "x y z i r g b" (one layout per scan, from its first
// full line); "0 0 0" with any or no remaining values is an invalid pixel. Intensity is kept as
// written ([0,1] or the integer form). Windows line ends and a missing final newline are accepted.

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::io {

struct PtxReadOptions {
  bool dropNonFinite = false;  // make NaN/inf points invalid pixels instead of failing
  core::ProgressSink* progress = nullptr;
  bool partial = false;  // a scan whose header promises more points than follow: read those, the rest invalid
};

[[nodiscard]] core::Result<core::Dataset> readPtx(const std::vector<std::string>& paths,
                                                  const PtxReadOptions& options = {});
// One buffer in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readPtxBuffer(const char* data, std::size_t size, const std::string& name,
                                                        const PtxReadOptions& options = {});

}  // namespace pcan::io
