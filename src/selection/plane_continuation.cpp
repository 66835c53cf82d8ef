#include "selection/plane_continuation.h"

#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <utility>

#include "selection/sort_ids.h"
#include "spatial/plane_fit.h"

namespace pcan::selection {

namespace {

struct RegionPlane {
  Eigen::Vector3d centre, normal, u, v;  // u, v: in-plane axes
  double band = 0;                       // half-width of the candidates' band
};

Eigen::Vector3d at(const core::PointCloud& cloud, std::uint32_t i) {
  const core::Vec3f& p = cloud.positions[i];
  return {p.x, p.y, p.z};
}

// The region's plane, if it is one (plane_continuation.h).
std::optional<RegionPlane> planeOf(const core::PointCloud& cloud, const std::vector<std::uint32_t>& region,
                                   const PlaneContinuation& o) {
  if (region.size() < 50) return std::nullopt;
  spatial::ScatterAccumulator scatter(cloud.positions[region.front()]);
  for (std::uint32_t i : region) scatter.add(cloud.positions[i]);
  const spatial::PlaneFit fit = scatter.fit();
  if (!fit.valid || std::sqrt(fit.narrowVariance) < o.minWidthM) return std::nullopt;
  RegionPlane p;
  p.centre = scatter.mean();
  p.normal = fit.normal.cast<double>().normalized();
  p.u = p.normal.unitOrthogonal();
  p.v = p.normal.cross(p.u);
  // Robust residual width over an even sample: the median ignores the crease points a growth takes.
  const std::size_t step = std::max<std::size_t>(1, region.size() / 20000);
  std::vector<double> residuals;
  for (std::size_t k = 0; k < region.size(); k += step) {
    residuals.push_back(std::abs(p.normal.dot(at(cloud, region[k]) - p.centre)));
  }
  const auto middle = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 2);
  std::nth_element(residuals.begin(), middle, residuals.end());
  const double sigma = 1.4826 * *middle;
  if (sigma > o.maxNoiseM) return std::nullopt;
  p.band = std::max(3 * sigma, o.bandM);
  return p;
}

// The band's test, in float as both ways of finding candidates evaluate it.
struct BandTest {
  Eigen::Vector3f normal;
  float offset, band;
  double minCos;
  BandTest(const RegionPlane& p, double minCosine)
      : normal(p.normal.cast<float>()),
        offset(static_cast<float>(p.normal.dot(p.centre))),
        band(static_cast<float>(p.band)),
        minCos(minCosine) {}
  [[nodiscard]] bool inBand(const core::Vec3f& q) const {
    return std::abs(normal.x() * q.x + normal.y() * q.y + normal.z() * q.z - offset) <= band;
  }
  [[nodiscard]] bool agrees(const core::Vec3f& m) const {
    return std::abs(normal.x() * m.x + normal.y() * m.y + normal.z() * m.z) >= minCos;
  }
};

bool inSorted(const std::vector<std::uint32_t>& sorted, std::uint32_t i) {
  return std::binary_search(sorted.begin(), sorted.end(), i);
}

// Points off the region within the plane's band whose normals agree with the plane's, sorted.
std::vector<std::uint32_t> candidatesOf(const core::PointCloud& cloud, const std::vector<std::uint32_t>& region,
                                        const BandTest& test) {
  const std::size_t n = cloud.pointCount();
  constexpr std::size_t kBlocks = 256;
  std::vector<std::vector<std::uint32_t>> found(kBlocks);
  tbb::parallel_for(std::size_t{0}, kBlocks, [&](std::size_t b) {
    const std::size_t end = n * (b + 1) / kBlocks;
    for (std::size_t i = n * b / kBlocks; i < end; ++i) {
      if (!test.inBand(cloud.positions[i]) || !test.agrees(cloud.normals[i])) continue;
      if (!inSorted(region, static_cast<std::uint32_t>(i))) found[b].push_back(static_cast<std::uint32_t>(i));
    }
  });
  std::vector<std::uint32_t> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return all;
}

// The same from the octree: the points of a slab a little wider than the band (the query's float
// rounding differs from the band's), then the band's own test.
std::vector<std::uint32_t> candidatesOf(const core::PointCloud& cloud, const spatial::Octree& octree,
                                        const std::vector<std::uint32_t>& region, const RegionPlane& p,
                                        const BandTest& test) {
  const spatial::Aabb& bounds = octree.root().bounds;
  const float reach = 2 * (bounds.max - bounds.min).norm() + 1.0f;
  spatial::OrientedBox slab;
  slab.centre = p.centre.cast<float>();
  slab.axes.col(0) = p.u.cast<float>();
  slab.axes.col(1) = p.v.cast<float>();
  slab.axes.col(2) = p.normal.cast<float>();
  // Each side's float rounding is a few ulps of the coordinates: metres apart only beyond 1000 km.
  const float margin = 1e-4f + 1e-6f * (reach + slab.centre.norm());
  slab.halfExtents = {reach, reach, test.band + margin};
  std::vector<std::uint32_t> inSlab;
  octree.orientedBoxQuery(slab, inSlab);
  std::erase_if(inSlab, [&](std::uint32_t i) {
    return !test.inBand(cloud.positions[i]) || !test.agrees(cloud.normals[i]) || inSorted(region, i);
  });
  sortIds(inSlab);
  return inSlab;
}

}  // namespace

std::vector<std::uint32_t> continueAcrossGaps(const core::PointCloud& cloud, std::vector<std::uint32_t> region,
                                              const PlaneContinuation& o, const spatial::Octree* octree) {
  if (o.maxGapM <= 0 || !cloud.hasNormals()) return region;
  const std::optional<RegionPlane> plane = planeOf(cloud, region, o);
  if (!plane) return region;
  const BandTest test(*plane, std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0));
  const std::vector<std::uint32_t> candidates =
      octree ? candidatesOf(cloud, *octree, region, *plane, test) : candidatesOf(cloud, region, test);
  // The region's own points off the plane or its normal are the other side of a crease, which
  // a growth takes with the crease's blended normals (a table top's 2 cm edges, 1.7 % of it).
  std::erase_if(region,
                [&](std::uint32_t i) { return !test.inBand(cloud.positions[i]) || !test.agrees(cloud.normals[i]); });
  if (candidates.empty() || region.empty()) return region;

  // Cells of the plane over the region and its candidates.
  const auto planar = [&](std::uint32_t i) {
    const Eigen::Vector3d d = at(cloud, i) - plane->centre;
    return Eigen::Vector2d(plane->u.dot(d), plane->v.dot(d));
  };
  Eigen::Vector2d lo = planar(region.front()), hi = lo;
  for (const std::vector<std::uint32_t>* ids : {&std::as_const(region), &candidates}) {
    for (std::uint32_t i : *ids) {
      const Eigen::Vector2d q = planar(i);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
  }
  constexpr int kReachCells = 6;
  double cell = o.maxGapM / kReachCells;
  constexpr double kMaxCells = 64e6;  // a building's floor: coarser cells, the same reach in metres
  const Eigen::Vector2d span = hi - lo;
  while ((span.x() / cell + 1) * (span.y() / cell + 1) > kMaxCells) cell *= 2;
  const int reach = std::max(1, static_cast<int>(std::lround(o.maxGapM / cell)));
  const auto cols = static_cast<std::int64_t>(span.x() / cell) + 1, rows = static_cast<std::int64_t>(span.y() / cell) + 1;
  const auto cellOf = [&](std::uint32_t i) {
    const Eigen::Vector2d q = (planar(i) - lo) / cell;
    const auto c = std::clamp<std::int64_t>(static_cast<std::int64_t>(q.x()), 0, cols - 1);
    const auto r = std::clamp<std::int64_t>(static_cast<std::int64_t>(q.y()), 0, rows - 1);
    return r * cols + c;
  };
  enum : std::uint8_t { kEmpty, kCandidate, kReached };
  std::vector<std::uint8_t> state(static_cast<std::size_t>(rows * cols), kEmpty);
  std::vector<std::int64_t> candidateCell(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    candidateCell[k] = cellOf(candidates[k]);
    state[static_cast<std::size_t>(candidateCell[k])] = kCandidate;
  }
  std::deque<std::int64_t> queue;
  for (std::uint32_t i : region) {
    const std::int64_t c = cellOf(i);
    if (state[static_cast<std::size_t>(c)] != kReached) {
      state[static_cast<std::size_t>(c)] = kReached;
      queue.push_back(c);
    }
  }
  while (!queue.empty()) {
    const std::int64_t c = queue.front();
    queue.pop_front();
    const std::int64_t r0 = c / cols, c0 = c % cols;
    for (std::int64_t dr = -reach; dr <= reach; ++dr) {
      const std::int64_t r = r0 + dr;
      if (r < 0 || r >= rows) continue;
      for (std::int64_t dc = -reach; dc <= reach; ++dc) {
        const std::int64_t cc = c0 + dc;
        if (cc < 0 || cc >= cols || dr * dr + dc * dc > reach * reach) continue;
        const std::int64_t next = r * cols + cc;
        if (state[static_cast<std::size_t>(next)] == kCandidate) {
          state[static_cast<std::size_t>(next)] = kReached;
          queue.push_back(next);
        }
      }
    }
  }
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (state[static_cast<std::size_t>(candidateCell[k])] == kReached) region.push_back(candidates[k]);
  }
  sortIds(region);
  return region;
}

}  // namespace pcan::selection
