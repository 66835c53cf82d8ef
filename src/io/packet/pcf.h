#pragma once
// PCF (point cloud file) and PMF (panoramic map file): docs/formats.md, "PCF" and "PMF".
// A packet is one PCF plus one PMF per map, named in the PCF relative to its folder.

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/common/staged_files.h"

namespace pcan::io {

// Writes `pcfPath` and beside it "<stem>_map<k>.pmf" for each map, replaced together
// (io/common/staged_files.h): an interrupted write leaves the old packet whole. Returns the PMF
// paths written through `pmfPaths` when not null.
[[nodiscard]] core::Status writePacket(const std::string& pcfPath, const core::Dataset& dataset,
                                       std::vector<std::string>* pmfPaths = nullptr);
// The same files staged in `set`, replaced when the caller commits it (with its other files).
[[nodiscard]] core::Status stagePacket(const std::string& pcfPath, const core::Dataset& dataset, StagedFileSet& set);
// Reads a PCF and the PMFs it names; arrays come back bit-identical to what was written.
[[nodiscard]] core::Result<core::Dataset> readPacket(const std::string& pcfPath,
                                                     core::ProgressSink* progress = nullptr);

// Single files, on bytes in memory (fuzz targets, tests). readPcfBuffer leaves maps empty and
// returns the PMF names in `pmfNames`.
[[nodiscard]] core::Result<core::PointCloud> readPcfBuffer(const char* data, std::size_t size, const std::string& name,
                                                           std::vector<std::string>& pmfNames);
[[nodiscard]] core::Result<core::PanoramicMap> readPmfBuffer(const char* data, std::size_t size,
                                                             const std::string& name);
[[nodiscard]] core::Status writePmf(const std::string& path, const core::PanoramicMap& map);

}  // namespace pcan::io
