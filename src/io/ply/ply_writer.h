#pragma once
// PLY writer: docs/formats.md, "PLY". binary_little_endian by default, ascii on request.
//
// Writes x y z (float, or double when the cloud has a non-zero origin so georeferenced values come
// back as they were read), then the attributes present: nx ny nz, red green blue [alpha] (uchar),
// intensity, curvature, scan/row/col for points from panoramic maps, and every extra field with
// its source type. Ascii numbers use the shortest text that reads back to the same value. The file
// is written atomically (io/common/atomic_file.h).

#include <string>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "core/progress.h"

namespace pcan::io {

struct PlyWriteOptions {
  bool ascii = false;
  std::vector<std::string> comments;  // written as "comment ..." lines
  core::ProgressSink* progress = nullptr;
};

[[nodiscard]] core::Status writePly(const std::string& path, const core::PointCloud& cloud,
                                    const PlyWriteOptions& options = {});

}  // namespace pcan::io
