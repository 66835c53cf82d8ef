#pragma once
// Loading a dataset to work on (issues 3 and 13): read it (io/dataset_io.h), then estimate
// normals where it has none (spatial/normal_estimation.h), so that every dataset can be annotated
// with the tools that need them. The pipeline lives here, not in io, which only reads and writes
// files; the document opens through it, and so do the commands that need normals.

#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "spatial/normal_estimation.h"

namespace pcan::document {

enum class NormalsOnLoad {
  Skip,         // leave the file's attributes as they are (inspection, conversion without --normals)
  WhenMissing,  // estimate them when the file has none; keep a file's own normals (a file's normals
                // without curvature: IndexCache::curvature() estimates it after load, for one-click)
  Recompute,    // estimate them even when the file has some
};

struct LoadOptions {
  bool dropNonFinite = false;  // and text files' lines that do not fit their columns
  std::string columns;         // text files: what each column holds ("x,y,z,r,g,b"), guessed when empty
  bool partial = false;        // PTX: a scan shorter than its header promises is read as far as it goes
  core::ProgressSink* progress = nullptr;  // reading and normals; cancel through it
  NormalsOnLoad normals = NormalsOnLoad::WhenMissing;
  spatial::NormalOptions normalOptions;           // its progress sink is ignored: `progress` above is used
  spatial::NormalReport* normalReport = nullptr;  // filled when normals were estimated
};

// Several PTX files load into one dataset (one map per scan); PLY and PCF take one path each.
// Estimated normals are noted in dataset.notes ("estimated normals: ...").
[[nodiscard]] core::Result<core::Dataset> loadDataset(const std::vector<std::string>& paths,
                                                      const LoadOptions& options = {});

// The normals step on its own, for a dataset already in memory.
[[nodiscard]] core::Status estimateNormalsOnLoad(core::Dataset& dataset, const LoadOptions& options);

}  // namespace pcan::document
