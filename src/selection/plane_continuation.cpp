#include "selection/plane_continuation.h"

#include <tbb/parallel_for.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <optional>
#include <tuple>
#include <utility>

#include "core/point_flags.h"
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

// A rectangle of the plane's (u, v) coordinates, metres from its centre.
struct Window {
  Eigen::Vector2d lo, hi;
  [[nodiscard]] bool contains(const Eigen::Vector2d& q) const {
    return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
  }
  [[nodiscard]] bool contains(const Window& w) const { return contains(w.lo) && contains(w.hi); }
  [[nodiscard]] Window grown(double m) const { return {lo.array() - m, hi.array() + m}; }
};

Eigen::Vector2d planarOf(const RegionPlane& p, const Eigen::Vector3d& at) {
  const Eigen::Vector3d d = at - p.centre;
  return {p.u.dot(d), p.v.dot(d)};
}

// A candidate: in the band, its normal agreeing, not in the region, within the window.
struct CandidateTest {
  const core::PointCloud& cloud;
  const core::PointFlags& inRegion;
  const RegionPlane& plane;
  const BandTest& band;
  [[nodiscard]] bool operator()(std::uint32_t i, const Window& window) const {
    return band.inBand(cloud.positions[i]) && band.agrees(cloud.normals[i]) && !inRegion.test(i) &&
           window.contains(planarOf(plane, at(cloud, i)));
  }
};

// The candidates of the window by a pass over the whole cloud.
std::vector<std::uint32_t> candidatesOf(const CandidateTest& isCandidate, const Window& window) {
  const std::size_t n = isCandidate.cloud.pointCount();
  constexpr std::size_t kBlocks = 256;
  std::vector<std::vector<std::uint32_t>> found(kBlocks);
  tbb::parallel_for(std::size_t{0}, kBlocks, [&](std::size_t b) {
    const std::size_t end = n * (b + 1) / kBlocks;
    for (std::size_t i = n * b / kBlocks; i < end; ++i) {
      if (isCandidate(static_cast<std::uint32_t>(i), window)) found[b].push_back(static_cast<std::uint32_t>(i));
    }
  });
  std::vector<std::uint32_t> all;
  for (const auto& f : found) all.insert(all.end(), f.begin(), f.end());
  return all;
}

// The same from the octree: the points of the window's slab, a little larger than the band and the
// window (the query's float rounding differs from their tests), then the candidate test.
std::vector<std::uint32_t> candidatesOf(const CandidateTest& isCandidate, const Window& window,
                                        const spatial::Octree& octree) {
  const RegionPlane& p = isCandidate.plane;
  const Eigen::Vector2d mid = (window.lo + window.hi) / 2, half = (window.hi - window.lo) / 2;
  spatial::OrientedBox slab;
  slab.centre = (p.centre + p.u * mid.x() + p.v * mid.y()).cast<float>();
  slab.axes.col(0) = p.u.cast<float>();
  slab.axes.col(1) = p.v.cast<float>();
  slab.axes.col(2) = p.normal.cast<float>();
  // Each side's float rounding is a few ulps of the coordinates: metres apart only beyond 1000 km.
  const float margin = 1e-4f + 1e-6f * static_cast<float>(half.norm() + slab.centre.norm());
  slab.halfExtents = {static_cast<float>(half.x()) + margin, static_cast<float>(half.y()) + margin,
                      isCandidate.band.band + margin};
  std::vector<std::uint32_t> inSlab;
  octree.orientedBoxQuery(slab, inSlab);
  std::erase_if(inSlab, [&](std::uint32_t i) { return !isCandidate(i, window); });
  sortIds(inSlab);  // not by the thread's flags: the region holds them
  return inSlab;
}

// The candidates reachable from the region's cells through steps of at most maxGapM, over square
// cells of the window, and the bounds of what was reached.
std::pair<std::vector<std::uint32_t>, Window> reachable(const core::PointCloud& cloud, const RegionPlane& plane,
                                                        const std::vector<std::uint32_t>& region,
                                                        const std::vector<std::uint32_t>& candidates,
                                                        const Window& window, double maxGapM) {
  const auto planar = [&](std::uint32_t i) { return planarOf(plane, at(cloud, i)); };
  constexpr int kReachCells = 6;
  double cell = maxGapM / kReachCells;
  constexpr double kMaxCells = 64e6;  // a building's floor: coarser cells, the same reach in metres
  const Eigen::Vector2d span = window.hi - window.lo;
  while ((span.x() / cell + 1) * (span.y() / cell + 1) > kMaxCells) cell *= 2;
  const int reach = std::max(1, static_cast<int>(std::lround(maxGapM / cell)));
  const auto cols = static_cast<std::int64_t>(span.x() / cell) + 1, rows = static_cast<std::int64_t>(span.y() / cell) + 1;
  const auto cellOf = [&](const Eigen::Vector2d& q) {
    const Eigen::Vector2d at = (q - window.lo) / cell;
    const auto c = std::clamp<std::int64_t>(static_cast<std::int64_t>(at.x()), 0, cols - 1);
    const auto r = std::clamp<std::int64_t>(static_cast<std::int64_t>(at.y()), 0, rows - 1);
    return r * cols + c;
  };
  enum : std::uint8_t { kEmpty, kCandidate, kReached };
  std::vector<std::uint8_t> state(static_cast<std::size_t>(rows * cols), kEmpty);
  std::vector<std::int64_t> candidateCell(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    candidateCell[k] = cellOf(planar(candidates[k]));
    state[static_cast<std::size_t>(candidateCell[k])] = kCandidate;
  }
  Window reached{planar(region.front()), planar(region.front())};
  std::deque<std::int64_t> queue;
  for (std::uint32_t i : region) {
    const Eigen::Vector2d q = planar(i);
    reached = {reached.lo.cwiseMin(q), reached.hi.cwiseMax(q)};
    const std::int64_t c = cellOf(q);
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
  std::vector<std::uint32_t> joined;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (state[static_cast<std::size_t>(candidateCell[k])] != kReached) continue;
    joined.push_back(candidates[k]);
    const Eigen::Vector2d q = planar(candidates[k]);
    reached = {reached.lo.cwiseMin(q), reached.hi.cwiseMax(q)};
  }
  // A cell's points lie up to a cell from its corner: what was reached links that much further.
  return {std::move(joined), reached.grown(maxGapM + 2 * cell * std::numbers::sqrt2)};
}

}  // namespace

std::vector<std::uint32_t> continueAcrossGaps(const core::PointCloud& cloud, std::vector<std::uint32_t> region,
                                              const PlaneContinuation& o, const spatial::Octree* octree) {
  if (o.maxGapM <= 0 || !cloud.hasNormals()) return region;
  const std::optional<RegionPlane> plane = planeOf(cloud, region, o);
  if (!plane) return region;
  const BandTest band(*plane, std::cos(std::clamp(o.maxAngleDeg, 0.0, 90.0) * std::numbers::pi / 180.0));
  core::ScopedPointFlags inRegion(cloud.pointCount());
  for (std::uint32_t i : region) inRegion->set(i);
  const CandidateTest isCandidate{cloud, *inRegion, *plane, band};
  // The region's own points off the plane or its normal are the other side of a crease, which
  // a growth takes with the crease's blended normals (a table top's 2 cm edges, 1.7 % of it).
  std::vector<std::uint32_t> kept = region;
  std::erase_if(kept, [&](std::uint32_t i) { return !band.inBand(cloud.positions[i]) || !band.agrees(cloud.normals[i]); });
  if (kept.empty()) {
    inRegion->reset(region);
    return kept;
  }
  // The candidates are looked for near the region only (the plane of a table top crosses a whole
  // building: issue 16), in a window of the plane that grows until what was reached, with a
  // step's reach around it, lies inside it: no candidate outside the window could have joined.
  Window window{planarOf(*plane, at(cloud, kept.front())), planarOf(*plane, at(cloud, kept.front()))};
  for (std::uint32_t i : kept) {
    const Eigen::Vector2d q = planarOf(*plane, at(cloud, i));
    window = {window.lo.cwiseMin(q), window.hi.cwiseMax(q)};
  }
  window = window.grown(2 * o.maxGapM);
  std::vector<std::uint32_t> joined;
  for (int widening = 0; widening < 64; ++widening) {  // 64: a safeguard, a few suffice
    const std::vector<std::uint32_t> candidates =
        octree ? candidatesOf(isCandidate, window, *octree) : candidatesOf(isCandidate, window);
    Window reached;
    std::tie(joined, reached) = reachable(cloud, *plane, kept, candidates, window, o.maxGapM);
    if (window.contains(reached)) break;
    // Reached past the window: widened to what was reached and the window's size beyond it.
    const Eigen::Vector2d size = window.hi - window.lo;
    window = {window.lo.cwiseMin(reached.lo - size), window.hi.cwiseMax(reached.hi + size)};
  }
  inRegion->reset(region);
  // Both sorted (the region's kept points, the candidates that joined) and disjoint.
  std::vector<std::uint32_t> all(kept.size() + joined.size());
  std::merge(kept.begin(), kept.end(), joined.begin(), joined.end(), all.begin());
  return all;
}

}  // namespace pcan::selection
