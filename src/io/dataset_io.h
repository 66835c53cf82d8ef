#pragma once
// One entry point for reading and saving whole datasets, by file extension or explicit format.
// Unknown formats get an error listing the known ones. Reading only: the pipeline that makes a
// dataset ready to annotate (normals where missing) is document/dataset_loading.h.

#include <optional>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::io {

enum class FileFormat { Ply, Ptx, Pcf, Pcd, Pts, Xyz, Las, E57 };

// From the extension (case-insensitive): .ply, .ptx, .pcf, .pcd, .pts, .xyz .txt .csv .asc (Xyz), .las
// .laz (Las: a LAZ file is refused with a message saying why), .e57.
[[nodiscard]] core::Result<FileFormat> formatFromPath(const std::string& path);
// "ply", "ptx", "pcf", "pcd", "pts", "xyz" (also "txt", "csv", "asc"), "las" (also "laz"), "e57".
[[nodiscard]] core::Result<FileFormat> formatFromName(const std::string& name);
[[nodiscard]] const char* formatName(FileFormat format);

struct ReadOptions {
  bool dropNonFinite = false;  // PLY, PTX: NaN points; text files: every line that does not fit
  core::ProgressSink* progress = nullptr;
  std::string columns;  // text files: "x,y,z,r,g,b", what each column holds (guessed when empty)
  bool partial = false;  // PTX: a scan shorter than its header says is read as far as it goes
};

// Several PTX files read into one dataset (one map per scan); the others take one path each.
[[nodiscard]] core::Result<core::Dataset> readDataset(const std::vector<std::string>& paths,
                                                      const ReadOptions& options = {});

struct SaveOptions {
  std::optional<FileFormat> format;  // from the extension when empty
  bool ascii = false;                // PLY only
  core::ProgressSink* progress = nullptr;
};

// PLY, PCD (binary, unorganized), LAS (1.4) or PCF (+PMFs); PTX, PTS, XYZ and E57 are input only (for now).
[[nodiscard]] core::Status saveDataset(const std::string& path, const core::Dataset& dataset,
                                       const SaveOptions& options = {});

}  // namespace pcan::io
