#include "segmentation/plane_detection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <new>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_set>

#include "segmentation/efficient_ransac.h"
#include "segmentation/region_growing_planes.h"
#include "spatial/plane_fit.h"

namespace pcan::segmentation {

namespace {

constexpr double kMergeCos = 0.99939;  // cos 2 degrees
constexpr double kNoiseFloorM = 2e-4;
constexpr std::size_t kRansacPoints = 1'000'000;
// Reassignment takes a point within 4 noise widths of a plane whose normal is within 60 degrees of
// its own (or the user's threshold, if looser), and one within 1.5 noise widths whatever its
// normal: near edges the estimated normals bend, and a point that close to a plane is on it
// unless it faces away (a chair leg beside the floor does).
constexpr double kReassignCos = 0.5;

struct Working {
  Eigen::Vector3d normal;
  double offset = 0, noise = 0;
  std::vector<std::uint32_t> members;  // indices into the considered points
};

Eigen::Vector3d at(const std::vector<core::Vec3f>& p, std::uint32_t i) { return {p[i].x, p[i].y, p[i].z}; }

// Least squares plane through the members (keeping the normal's side), and its noise.
void refit(Working& w, const std::vector<core::Vec3f>& points) {
  if (w.members.size() < 3) return;
  spatial::ScatterAccumulator scatter(points[w.members.front()]);
  for (std::uint32_t i : w.members) scatter.add(points[i]);
  const spatial::PlaneFit fit = scatter.fit();
  if (!fit.valid) return;
  Eigen::Vector3d n = fit.normal.cast<double>().normalized();
  if (n.dot(w.normal) < 0) n = -n;
  w.normal = n;
  w.offset = -w.normal.dot(scatter.mean());
  std::vector<double> residual(w.members.size());
  for (std::size_t k = 0; k < w.members.size(); ++k) residual[k] = std::abs(w.normal.dot(at(points, w.members[k])) + w.offset);
  auto middle = residual.begin() + static_cast<std::ptrdiff_t>(residual.size() / 2);
  std::nth_element(residual.begin(), middle, residual.end());
  w.noise = std::max(kNoiseFloorM, 1.4826 * *middle);
}

// Cells of cluster-epsilon size over a plane, where its points are.
class Support {
 public:
  Support(const Working& w, const std::vector<core::Vec3f>& points, double cell) : m_cell(cell) {
    m_u = w.normal.unitOrthogonal();
    m_v = w.normal.cross(m_u);
    for (std::uint32_t i : w.members) m_cells.insert(key(at(points, i), 0, 0));
  }
  [[nodiscard]] bool near(const Eigen::Vector3d& p) const {
    for (int du = -1; du <= 1; ++du) {
      for (int dv = -1; dv <= 1; ++dv) {
        if (m_cells.contains(key(p, du, dv))) return true;
      }
    }
    return false;
  }

 private:
  [[nodiscard]] std::uint64_t key(const Eigen::Vector3d& p, int du, int dv) const {
    const auto a = static_cast<std::int64_t>(std::floor(p.dot(m_u) / m_cell)) + du;
    const auto b = static_cast<std::int64_t>(std::floor(p.dot(m_v) / m_cell)) + dv;
    return (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b & 0xFFFFFFFF);
  }
  double m_cell;
  Eigen::Vector3d m_u, m_v;
  std::unordered_set<std::uint64_t> m_cells;
};

// Whether a point of `b` lies on `a`'s support: within the reach that step 3 gives `a`.
bool touches(const Support& a, const Working& b, const std::vector<core::Vec3f>& points) {
  return std::any_of(b.members.begin(), b.members.end(), [&](std::uint32_t i) { return a.near(at(points, i)); });
}

// Step 2: coplanar fragments that touch into one, largest first. Coplanar surfaces apart (two
// tables at one height) stay apart; and since step 3 takes a point only onto a plane whose
// support it touches, it cannot hand one's points to the other either.
void mergeCoplanar(std::vector<Working>& planes, const std::vector<core::Vec3f>& points, double cell) {
  for (bool merged = true; merged;) {
    merged = false;
    std::sort(planes.begin(), planes.end(), [](const Working& a, const Working& b) { return a.members.size() > b.members.size(); });
    for (std::size_t i = 0; i < planes.size() && !merged; ++i) {
      std::optional<Support> support;  // built only when a coplanar fragment needs it
      for (std::size_t j = i + 1; j < planes.size() && !merged; ++j) {
        const double c = planes[i].normal.dot(planes[j].normal);
        if (std::abs(c) < kMergeCos) continue;
        const double offsetJ = c > 0 ? planes[j].offset : -planes[j].offset;
        if (std::abs(planes[i].offset - offsetJ) > 2 * std::max(planes[i].noise, planes[j].noise)) continue;
        if (!support) support.emplace(planes[i], points, cell);
        if (!touches(*support, planes[j], points)) continue;
        planes[i].members.insert(planes[i].members.end(), planes[j].members.begin(), planes[j].members.end());
        planes.erase(planes.begin() + static_cast<std::ptrdiff_t>(j));
        refit(planes[i], points);
        merged = true;
      }
    }
  }
}

// Step 3: every point to the nearest plane it fits, near that plane's support.
void reassign(std::vector<Working>& planes, const std::vector<core::Vec3f>& points,
              const std::vector<core::Vec3f>& normals, double epsilon, double cell, double normalCos) {
  std::vector<Support> supports;
  for (const Working& w : planes) supports.emplace_back(w, points, cell);
  std::vector<std::uint32_t> best(points.size(), std::numeric_limits<std::uint32_t>::max());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1 << 13), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const Eigen::Vector3d p = at(points, static_cast<std::uint32_t>(i));
      const Eigen::Vector3d n(normals[i].x, normals[i].y, normals[i].z);
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < planes.size(); ++k) {
        const double tolerance = std::min(epsilon, 4 * planes[k].noise);
        const double d = std::abs(planes[k].normal.dot(p) + planes[k].offset);
        if (d > tolerance || d >= nearest) continue;
        // Within the noise itself a point is on the plane whatever its estimated normal says.
        if (d > 1.5 * planes[k].noise && std::abs(planes[k].normal.dot(n)) < normalCos) continue;
        if (!supports[k].near(p)) continue;
        nearest = d;
        best[i] = static_cast<std::uint32_t>(k);
      }
    }
  });
  for (Working& w : planes) w.members.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (best[i] < planes.size()) planes[best[i]].members.push_back(static_cast<std::uint32_t>(i));
  }
}

// The plane's normal toward the side its points face (their normals face the scanners): the
// majority of its members' votes, so that the same floor is (0, 0, 1) on every run.
void orientTowardMembers(Working& w, const std::vector<core::Vec3f>& normals) {
  std::ptrdiff_t votes = 0;
  for (std::uint32_t i : w.members) {
    const double c = w.normal.x() * normals[i].x + w.normal.y() * normals[i].y + w.normal.z() * normals[i].z;
    votes += c > 0 ? 1 : c < 0 ? -1 : 0;
  }
  if (votes >= 0) return;
  w.normal = -w.normal;
  w.offset = -w.offset;
}

core::Error cancelled() { return core::makeError(core::ErrorCode::Cancelled, "plane detection: cancelled"); }

}  // namespace

double PlaneDetection::coverage() const {
  std::size_t on = 0;
  for (const DetectedPlane& p : planes) on += p.inliers.size();
  return considered == 0 ? 0.0 : static_cast<double>(on) / static_cast<double>(considered);
}

// A function-try-block: CGAL's failed preconditions and a failed allocation end as an error
// naming the operation, never through the caller (issue 13).
core::Result<PlaneDetection> detectPlanes(const core::PointCloud& cloud, std::span<const std::uint32_t> subset,
                                          const PlaneDetectionOptions& o, core::ProgressSink* progress) try {
  if (!cloud.hasNormals()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "plane detection needs normals");
  }
  std::vector<std::uint32_t> ids(subset.begin(), subset.end());
  if (subset.empty()) {
    ids.resize(cloud.pointCount());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (!ids.empty() && ids.back() >= cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "plane detection: point " + std::to_string(ids.back()) + " does not exist");
  }
  std::vector<core::Vec3f> points(ids.size()), normals(ids.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    points[i] = cloud.positions[ids[i]];
    normals[i] = cloud.normals[ids[i]];
    const Eigen::Vector3d p = at(points, static_cast<std::uint32_t>(i));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  PlaneDetection result;
  result.considered = ids.size();
  if (ids.size() < 3) return result;
  const double diagonal = (hi - lo).norm();
  result.epsilonM = o.epsilonM.value_or(0.01 * diagonal);
  result.clusterEpsilonM = o.clusterEpsilonM.value_or(0.01 * diagonal);
  result.minPoints = o.minPoints.value_or(std::max<std::size_t>(3, ids.size() / 100));
  if (!(result.epsilonM > 0) || !(result.clusterEpsilonM > 0) || !(o.probability > 0 && o.probability < 1) ||
      !(o.normalThresholdDeg >= 0 && o.normalThresholdDeg <= 90)) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "plane detection: epsilon and cluster epsilon must be positive, the probability in (0, 1) "
                           "and the normal threshold 0 to 90 degrees");
  }
  const double normalCos = std::cos(o.normalThresholdDeg * std::numbers::pi / 180.0);
  detail::RansacParameters p{result.epsilonM, result.clusterEpsilonM, normalCos, o.probability, result.minPoints,
                             o.randomSeed};
  std::vector<detail::RansacShape> found;
  const auto keepGoing = [&](double fraction) {
    core::reportProgress(progress, 0.8 * std::clamp(fraction, 0.0, 1.0), "plane detection: RANSAC");
    return !core::cancelRequested(progress);
  };
  std::vector<Working> planes;
  if (o.method == PlaneMethod::EfficientRansac) {
    // With the refinement, RANSAC only has to find the planes: every point is assigned afterwards.
    // Past a million points it looks at an even subset (its time grows with the points, not the
    // planes), with the minimum scaled to match.
    const std::size_t stride = o.refine ? (points.size() + kRansacPoints - 1) / kRansacPoints : 1;
    std::vector<core::Vec3f> sampledPoints, sampledNormals;
    for (std::size_t i = 0; stride > 1 && i < points.size(); i += stride) {
      sampledPoints.push_back(points[i]);
      sampledNormals.push_back(normals[i]);
    }
    detail::RansacParameters sampled = p;
    sampled.minPoints = std::max<std::size_t>(3, p.minPoints / stride);
    const std::array<core::PrimitiveType, 1> planesOnly{core::PrimitiveType::Plane};
    if (!detail::detectRansacShapes(stride > 1 ? sampledPoints : points, stride > 1 ? sampledNormals : normals,
                                    planesOnly, sampled, keepGoing, found)) {
      return cancelled();
    }
    for (detail::RansacShape& f : found) {
      const auto& q = f.primitive.parameters;
      for (std::uint32_t& m : f.members) m = static_cast<std::uint32_t>(m * stride);  // back to every point's index
      planes.push_back({Eigen::Vector3d(q[0], q[1], q[2]), q[3], 0, std::move(f.members)});
    }
  } else {
    core::reportProgress(progress, 0.0, "plane detection: region growing");
    std::vector<std::vector<std::uint32_t>> regions;
    detail::growPlaneRegions(points, normals, result.epsilonM, o.normalThresholdDeg, result.minPoints, 12, regions);
    if (core::cancelRequested(progress)) return cancelled();
    for (auto& r : regions) {
      const core::Vec3f& n = normals[r.front()];
      Working w{Eigen::Vector3d(n.x, n.y, n.z), 0, 0, std::move(r)};
      refit(w, points);  // its least-squares plane (the region's own is CGAL's internal)
      planes.push_back(std::move(w));
    }
  }
  if (o.refine) {
    core::reportProgress(progress, 0.8, "plane detection: refining");
    for (Working& w : planes) refit(w, points);
    mergeCoplanar(planes, points, result.clusterEpsilonM);
    if (core::cancelRequested(progress)) return cancelled();
    reassign(planes, points, normals, result.epsilonM, result.clusterEpsilonM, std::min(normalCos, kReassignCos));
    std::erase_if(planes, [&](const Working& w) { return w.members.size() < result.minPoints; });
    for (Working& w : planes) refit(w, points);
  }
  std::sort(planes.begin(), planes.end(), [](const Working& a, const Working& b) { return a.members.size() > b.members.size(); });
  for (Working& w : planes) {
    orientTowardMembers(w, normals);
    DetectedPlane d;
    d.normal = w.normal;
    d.offset = w.offset - w.normal.dot(cloud.origin);  // local to global: x_local = x - origin
    d.noiseM = w.noise;
    for (std::uint32_t m : w.members) d.inliers.push_back(ids[m]);
    std::sort(d.inliers.begin(), d.inliers.end());
    result.planes.push_back(std::move(d));
  }
  core::reportProgress(progress, 1.0, "plane detection: done");
  return result;
} catch (const std::bad_alloc&) {
  return core::makeError(core::ErrorCode::IoFailure, "plane detection: out of memory");
} catch (const std::exception& e) {
  return core::makeError(core::ErrorCode::InvalidArgument, std::string("plane detection failed: ") + e.what());
}

}  // namespace pcan::segmentation
