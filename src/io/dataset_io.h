#pragma once
// One entry point for loading and saving whole datasets, by file extension or explicit format: what
// pcannotate and the GUI both call. Unknown formats get an error listing the known ones.

#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::io {

enum class FileFormat { Ply, Ptx, Pcf };

// From the extension (case-insensitive): .ply, .ptx, .pcf.
[[nodiscard]] core::Result<FileFormat> formatFromPath(const std::string& path);
// "ply", "ptx", "pcf".
[[nodiscard]] core::Result<FileFormat> formatFromName(const std::string& name);
[[nodiscard]] const char* formatName(FileFormat format);

struct LoadOptions {
  bool dropNonFinite = false;
  core::ProgressSink* progress = nullptr;
};

// Several PTX files load into one dataset (one map per scan); PLY and PCF take one path each.
[[nodiscard]] core::Result<core::Dataset> loadDataset(const std::vector<std::string>& paths,
                                                      const LoadOptions& options = {});

struct SaveOptions {
  std::optional<FileFormat> format;  // from the extension when empty
  bool ascii = false;                // PLY only
  core::ProgressSink* progress = nullptr;
};

// PLY or PCF (+PMFs); PTX is input only.
[[nodiscard]] core::Status saveDataset(const std::string& path, const core::Dataset& dataset,
                                       const SaveOptions& options = {});

}  // namespace pcan::io
