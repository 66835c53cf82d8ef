#include "selection/object_selection.h"

#include <cmath>
#include <numbers>
#include <string>

#include "selection/sort_ids.h"

namespace pcan::selection {

core::Result<std::vector<std::uint32_t>> selectSmoothRegion(const core::PointCloud& cloud, const spatial::KdTree& tree,
                                                            std::uint32_t seed, const SmoothGrowth& o) {
  const std::size_t n = cloud.pointCount();
  if (seed >= n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "object selection: point " + std::to_string(seed) +
                                                                 " does not exist (the cloud has " + std::to_string(n) +
                                                                 ")");
  }
  if (!cloud.hasNormals() || cloud.curvature.size() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "object selection needs normals and curvature");
  }
  if (tree.pointCount() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the k-d tree was built over another cloud");
  }
  const bool byColour = o.maxColourDistance >= 0 && cloud.hasColours();
  const double minCos = std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0);
  const double maxColourSquared = o.maxColourDistance * o.maxColourDistance;
  const auto k = static_cast<std::size_t>(std::max(2, o.neighbours));

  std::vector<std::uint8_t> taken(n, 0);
  std::vector<std::uint32_t> region{seed}, grow{seed};
  taken[seed] = 1;
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  while (!grow.empty()) {
    const std::uint32_t u = grow.back();
    grow.pop_back();
    const core::Vec3f& p = cloud.positions[u];
    const core::Vec3f& nu = cloud.normals[u];
    const std::size_t found = tree.knn({p.x, p.y, p.z}, k, ids.data(), d.data());
    for (std::size_t j = 0; j < found; ++j) {
      const std::uint32_t v = ids[j];
      if (taken[v]) continue;
      const core::Vec3f& nv = cloud.normals[v];
      if (std::abs(double{nu.x} * nv.x + double{nu.y} * nv.y + double{nu.z} * nv.z) < minCos) continue;
      if (byColour) {
        const core::Rgb8 a = cloud.colours[u], b = cloud.colours[v];
        const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
        if (dr * dr + dg * dg + db * db > maxColourSquared) continue;
      }
      taken[v] = 1;
      region.push_back(v);
      if (cloud.curvature[v] <= o.maxCurvature) grow.push_back(v);
    }
  }
  sortIds(region);
  return region;
}

}  // namespace pcan::selection
