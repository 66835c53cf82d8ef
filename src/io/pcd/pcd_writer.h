#pragma once
// PCD writer (binary, PCL 0.7): docs/formats.md, "PCD". Fields: x y z (float; double when the
// global coordinates reach beyond 10 km, where a float keeps less than a millimetre), rgb packed
// as PCL packs it (TYPE F), normal_x normal_y normal_z, curvature, intensity, every extra field
// with its type, then the caller's uint32 fields (`label` and `object` for a labelled export, as
// PCL's PointXYZRGBL reads `label`). Unorganized (WIDTH = points, HEIGHT 1); written atomically.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"

namespace pcan::io {

struct PcdWriteOptions {
  std::vector<std::pair<std::string, std::vector<std::uint32_t>>> uint32Fields;  // one value a point each
};

[[nodiscard]] core::Status writePcd(const std::string& path, const core::PointCloud& cloud,
                                    const PcdWriteOptions& options = {});

}  // namespace pcan::io
