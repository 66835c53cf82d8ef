#include "selection/scan_completion.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "selection/sort_ids.h"

namespace pcan::selection {

core::Result<std::vector<std::uint32_t>> completeAcrossScans(const core::PointCloud& cloud, const spatial::NeighbourIndex& tree,
                                                             const std::vector<std::uint32_t>& selected,
                                                             const ScanCompletion& o) {
  const std::size_t n = cloud.pointCount();
  if (!cloud.hasScanGrid()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "completing across scans needs points from panoramic maps (scan indices)");
  }
  if (!cloud.hasNormals())
    return core::makeError(core::ErrorCode::InvalidArgument, "completing across scans needs normals");
  if (tree.pointCount() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the k-d tree was built over another cloud");
  }
  for (std::uint32_t id : selected) {
    if (id >= n)
      return core::makeError(core::ErrorCode::InvalidArgument,
                             "selected point " + std::to_string(id) + " does not exist");
  }
  const bool byColour = o.maxColourDistance >= 0 && cloud.hasColours();
  const double minCos = std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0);
  const double maxColourSquared = o.maxColourDistance * o.maxColourDistance;
  // How far to look: maxDistanceM, or twice the points' spacing where the scans are sparser (a
  // coarse scan's points lie several centimetres apart, and no other scan's point is within 2 cm
  // of one along the surface). The spacing: the median distance from a sample of the selected
  // points to their nearest neighbour. Accepted points stay within maxDistanceM of the selected
  // point's tangent plane, so the wider look does not leave the surface.
  const double offPlane = std::max(0.0, o.maxDistanceM);
  double spacing = 0;
  {
    std::vector<double> nearest;
    const std::size_t step = std::max<std::size_t>(1, selected.size() / 256);
    for (std::size_t i = 0; i < selected.size(); i += step) {
      const core::Vec3f& p = cloud.positions[selected[i]];
      const std::vector<spatial::Neighbour> two = tree.knn({p.x, p.y, p.z}, 2);
      if (two.size() == 2) nearest.push_back(std::sqrt(static_cast<double>(two[1].squaredDistanceM2)));
    }
    if (!nearest.empty()) {
      std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
      spacing = nearest[nearest.size() / 2];
    }
  }
  const auto radius = static_cast<float>(std::min(kMaxReachM, std::max(offPlane, 2 * spacing)));

  // Each selected point proposes its similar neighbours from other scans, on all cores.
  tbb::enumerable_thread_specific<std::vector<std::uint32_t>> proposed;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, selected.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      auto& mine = proposed.local();
                      std::vector<spatial::Neighbour> near;
                      for (std::size_t i = r.begin(); i < r.end(); ++i) {
                        const std::uint32_t u = selected[i];
                        const core::Vec3f& p = cloud.positions[u];
                        const core::Vec3f& nu = cloud.normals[u];
                        tree.radius({p.x, p.y, p.z}, radius, near, false);
                        for (const spatial::Neighbour& nb : near) {
                          const std::uint32_t v = nb.id;
                          if (cloud.scanIndex[v] == cloud.scanIndex[u]) continue;
                          const core::Vec3f& pv = cloud.positions[v];
                          const double along = double{nu.x} * (pv.x - p.x) + double{nu.y} * (pv.y - p.y) +
                                               double{nu.z} * (pv.z - p.z);
                          if (std::abs(along) > offPlane) continue;
                          const core::Vec3f& nv = cloud.normals[v];
                          if (std::abs(double{nu.x} * nv.x + double{nu.y} * nv.y + double{nu.z} * nv.z) < minCos)
                            continue;
                          if (byColour) {
                            const core::Rgb8 a = cloud.colours[u], b = cloud.colours[v];
                            const double dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
                            if (dr * dr + dg * dg + db * db > maxColourSquared) continue;
                          }
                          mine.push_back(v);
                        }
                      }
                    });
  std::vector<std::uint32_t> out = selected;
  for (const auto& mine : proposed) out.insert(out.end(), mine.begin(), mine.end());
  sortIds(out);
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace pcan::selection
