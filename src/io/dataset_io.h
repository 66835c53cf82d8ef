#pragma once
// One entry point for loading and saving whole datasets, by file extension or explicit format: what
// pcannotate and the GUI both call. Unknown formats get an error listing the known ones.

#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "spatial/normal_estimation.h"

namespace pcan::io {

enum class FileFormat { Ply, Ptx, Pcf };

// From the extension (case-insensitive): .ply, .ptx, .pcf.
[[nodiscard]] core::Result<FileFormat> formatFromPath(const std::string& path);
// "ply", "ptx", "pcf".
[[nodiscard]] core::Result<FileFormat> formatFromName(const std::string& name);
[[nodiscard]] const char* formatName(FileFormat format);

// Normals on load (issue 3): every dataset can be annotated, so a cloud without normals gets them.
enum class NormalsOnLoad {
  Skip,         // leave the file's attributes as they are (inspection, conversion without --normals)
  WhenMissing,  // estimate them when the file has none; keep a file's own normals
  Recompute,    // estimate them even when the file has some
};

struct LoadOptions {
  bool dropNonFinite = false;
  core::ProgressSink* progress = nullptr;
  NormalsOnLoad normals = NormalsOnLoad::WhenMissing;
  spatial::NormalOptions normalOptions;           // its progress sink is ignored: `progress` above is used
  spatial::NormalReport* normalReport = nullptr;  // filled when normals were estimated
};

// Several PTX files load into one dataset (one map per scan); PLY and PCF take one path each.
// Estimated normals are noted in dataset.notes ("estimated normals: ...").
[[nodiscard]] core::Result<core::Dataset> loadDataset(const std::vector<std::string>& paths,
                                                      const LoadOptions& options = {});

// The normals step of loadDataset on its own, for a dataset already in memory.
[[nodiscard]] core::Status estimateNormalsOnLoad(core::Dataset& dataset, const LoadOptions& options);

struct SaveOptions {
  std::optional<FileFormat> format;  // from the extension when empty
  bool ascii = false;                // PLY only
  core::ProgressSink* progress = nullptr;
};

// PLY or PCF (+PMFs); PTX is input only.
[[nodiscard]] core::Status saveDataset(const std::string& path, const core::Dataset& dataset,
                                       const SaveOptions& options = {});

}  // namespace pcan::io
