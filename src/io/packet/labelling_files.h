#pragma once
// GLF (geometric labelling) and SLF (semantic labelling): docs/formats.md, "GLF" and "SLF".
// Together they hold the whole group state of core::Labelling: membership, name, label, colour,
// lock/visible/selected flags, primitive and invalid pixels, so it round-trips exactly.

#include <string>
#include <vector>

#include "core/error.h"
#include "core/labelling.h"
#include "io/common/staged_files.h"

namespace pcan::io {

// Writes both files, replaced together (io/common/staged_files.h): never a new GLF with an old SLF.
[[nodiscard]] core::Status writeLabelling(const std::string& glfPath, const std::string& slfPath,
                                          const core::Labelling& labelling);
// The same files staged in `set`, replaced when the caller commits it (with its other files).
[[nodiscard]] core::Status stageLabelling(const std::string& glfPath, const std::string& slfPath,
                                          const core::Labelling& labelling, StagedFileSet& set);
// Reads both and checks them against each other and against the dataset they annotate:
// pointCount points, maps of mapPixelCounts pixels each.
[[nodiscard]] core::Result<core::Labelling> readLabelling(const std::string& glfPath, const std::string& slfPath,
                                                          std::size_t pointCount,
                                                          const std::vector<std::uint64_t>& mapPixelCounts);

// Single files on bytes in memory (fuzz targets, tests).
[[nodiscard]] core::Result<core::Labelling> readGlfBuffer(const char* data, std::size_t size, const std::string& name);
// Applies an SLF to a labelling read from the GLF: sets each group's label, checks per-point labels.
[[nodiscard]] core::Status applySlfBuffer(const char* data, std::size_t size, const std::string& name,
                                          core::Labelling& labelling);

}  // namespace pcan::io
