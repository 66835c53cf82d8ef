#include "segmentation/shape_fitting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/primitive_geometry.h"
#include "segmentation/efficient_ransac.h"
#include "segmentation/primitive_refit.h"
#include "spatial/kd_tree.h"
#include "spatial/plane_fit.h"

namespace pcan::segmentation {

namespace {

constexpr std::array<core::PrimitiveType, 5> kTypes{core::PrimitiveType::Plane, core::PrimitiveType::Sphere,
                                                    core::PrimitiveType::Cylinder, core::PrimitiveType::Cone,
                                                    core::PrimitiveType::Torus};

// A primitive found on local offsets, moved to the global frame (its points shift by the origin).
core::Primitive toGlobal(core::Primitive p, const Eigen::Vector3d& origin) {
  auto& q = p.parameters;
  if (p.type == core::PrimitiveType::Plane) {
    q[3] -= Eigen::Vector3d(q[0], q[1], q[2]).dot(origin);
  } else {
    for (int k = 0; k < 3; ++k) q[static_cast<std::size_t>(k)] += origin[k];
  }
  return p;
}

// The selection's noise and point spacing: over a sample of points, the plane of each one's 16
// nearest (median distance to it x 1.4826) and the distance to its nearest other point (median).
void measure(const core::PointCloud& selected, double& noise, double& spacing) {
  const spatial::KdTree tree(selected);
  std::vector<double> residuals, gaps;
  const std::size_t n = selected.pointCount(), step = std::max<std::size_t>(1, n / 2000);
  for (std::size_t i = 0; i < n; i += step) {
    const core::Vec3f& p = selected.positions[i];
    const auto near = tree.knn({p.x, p.y, p.z}, 16);
    if (near.size() < 5) continue;
    gaps.push_back(std::sqrt(near[1].squaredDistanceM2));
    spatial::ScatterAccumulator scatter(p);
    for (const auto& q : near) scatter.add(selected.positions[q.id]);
    const spatial::PlaneFit fit = scatter.fit();
    if (!fit.valid) continue;
    residuals.push_back(std::abs(fit.normal.cast<double>().dot(Eigen::Vector3d(p.x, p.y, p.z) - scatter.mean())));
  }
  const auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  noise = 1.4826 * median(residuals);
  spacing = median(gaps);
}

// CGAL's shape from its minimal sample, made a least-squares fit: refitted to its members, which
// are then chosen again (within epsilon of the surface, normal agreeing), twice. A cone whose axis
// CGAL points the other way is turned first (the surface of one nappe depends on it).
void refine(ShapeFit& fit, std::vector<std::uint32_t>& members, const std::vector<Eigen::Vector3d>& points,
            std::span<const core::Vec3f> normals, double epsilon, double normalCos) {
  // An even subset of at most 3 000 members: the fit's parameters settle long before, and each
  // Levenberg-Marquardt step costs a distance per parameter per point.
  const auto gather = [&](const std::vector<std::uint32_t>& ids) {
    std::vector<Eigen::Vector3d> out;
    const std::size_t step = std::max<std::size_t>(1, ids.size() / 3000);
    for (std::size_t k = 0; k < ids.size(); k += step) out.push_back(points[ids[k]]);
    return out;
  };
  if (fit.type == core::PrimitiveType::Cone) {
    core::Primitive turned = fit.primitive;
    for (int k = 3; k < 6; ++k) turned.parameters[static_cast<std::size_t>(k)] *= -1;
    const auto inliers = gather(members);
    if (detail::meanSquaredDistance(turned, inliers) < detail::meanSquaredDistance(fit.primitive, inliers)) {
      fit.primitive = turned;
    }
  }
  for (int round = 0; round < 2; ++round) {
    fit.primitive = detail::refitPrimitive(fit.primitive, gather(members));
    std::vector<std::uint32_t> again;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (std::abs(core::primitiveSignedDistance(fit.primitive, points[i])) > epsilon) continue;
      const Eigen::Vector3d n(normals[i].x, normals[i].y, normals[i].z);
      if (std::abs(core::primitiveNormalAt(fit.primitive, points[i]).dot(n)) < normalCos) continue;
      again.push_back(static_cast<std::uint32_t>(i));
    }
    if (again.size() < 10) break;
    members.swap(again);
  }
}

}  // namespace

const ShapeFit* FitReport::fit(core::PrimitiveType type) const {
  for (const ShapeFit& f : fits) {
    if (f.type == type) return &f;
  }
  return nullptr;
}

core::Result<FitReport> fitShapes(const core::PointCloud& cloud, std::span<const std::uint32_t> selection,
                                  const FitOptions& o, core::ProgressSink* progress) {
  if (!cloud.hasNormals()) return core::makeError(core::ErrorCode::InvalidArgument, "shape fitting needs normals");
  FitReport report;
  report.selection.assign(selection.begin(), selection.end());
  std::sort(report.selection.begin(), report.selection.end());
  report.selection.erase(std::unique(report.selection.begin(), report.selection.end()), report.selection.end());
  if (report.selection.size() < 10) {
    return core::makeError(core::ErrorCode::InvalidArgument, "shape fitting needs a selection of at least 10 points");
  }
  if (report.selection.back() >= cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "shape fitting: point " + std::to_string(report.selection.back()) + " does not exist");
  }
  core::PointCloud selected;
  selected.origin = cloud.origin;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t i : report.selection) {
    selected.positions.push_back(cloud.positions[i]);
    selected.normals.push_back(cloud.normals[i]);
    const Eigen::Vector3d p(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double size = (hi - lo).norm();
  double spacing = 0;
  measure(selected, report.noiseM, spacing);
  report.epsilonM = o.epsilonM.value_or(std::max(3 * report.noiseM, 0.002 * size));
  report.clusterEpsilonM = o.clusterEpsilonM.value_or(std::max(4 * spacing, 0.01 * size));
  report.minPoints = o.minPoints.value_or(std::max<std::size_t>(10, report.selection.size() / 10));
  const double normalCos = std::cos(o.normalThresholdDeg * std::numbers::pi / 180.0);
  const std::size_t n = report.selection.size();
  std::vector<Eigen::Vector3d> global(n);
  for (std::size_t i = 0; i < n; ++i) {
    global[i] = cloud.origin + Eigen::Vector3d(selected.positions[i].x, selected.positions[i].y, selected.positions[i].z);
  }
  const int runs = std::max(1, o.runs);
  for (std::size_t t = 0; t < kTypes.size(); ++t) {
    ShapeFit fit;
    fit.type = kTypes[t];
    std::vector<std::uint32_t> bestMembers;
    for (int run = 0; run < runs; ++run) {
      const double done = static_cast<double>(t * static_cast<std::size_t>(runs) + static_cast<std::size_t>(run)) /
                          static_cast<double>(kTypes.size() * static_cast<std::size_t>(runs));
      const auto keepGoing = [&](double) {
        core::reportProgress(progress, done, "fitting shapes");
        return !core::cancelRequested(progress);
      };
      detail::RansacParameters p{report.epsilonM, report.clusterEpsilonM, normalCos, o.probability, report.minPoints,
                                 o.randomSeed + static_cast<std::uint32_t>(run)};
      std::vector<detail::RansacShape> shapes;
      const std::array<core::PrimitiveType, 1> only{kTypes[t]};
      if (!detail::detectRansacShapes(selected.positions, selected.normals, only, p, keepGoing, shapes)) {
        return core::makeError(core::ErrorCode::Cancelled, "shape fitting: cancelled");
      }
      for (detail::RansacShape& s : shapes) {
        if (s.members.size() <= bestMembers.size()) continue;
        bestMembers = std::move(s.members);
        fit.primitive = toGlobal(s.primitive, cloud.origin);
        fit.found = true;
      }
    }
    if (fit.found) {
      refine(fit, bestMembers, global, selected.normals, report.epsilonM, normalCos);
      fit.coverage = static_cast<double>(bestMembers.size()) / static_cast<double>(n);
      fit.distances.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        fit.distances[i] = static_cast<float>(std::abs(core::primitiveSignedDistance(fit.primitive, global[i])));
      }
      double sum = 0;
      for (std::uint32_t m : bestMembers) {
        sum += double{fit.distances[m]} * fit.distances[m];
        fit.inliers.push_back(report.selection[m]);
      }
      fit.meanSquaredErrorM2 = bestMembers.empty() ? 0 : sum / static_cast<double>(bestMembers.size());
      std::sort(fit.inliers.begin(), fit.inliers.end());
    }
    report.fits.push_back(std::move(fit));
  }
  report.quadric = fitQuadric(global);
  double bestCoverage = 0, lowestError = std::numeric_limits<double>::infinity();
  for (const ShapeFit& f : report.fits) bestCoverage = std::max(bestCoverage, f.coverage);
  const auto acceptable = [&](const ShapeFit& f) {
    return f.found && f.coverage >= o.minCoverage && f.coverage >= 0.6 * bestCoverage;
  };
  for (const ShapeFit& f : report.fits) {
    if (acceptable(f)) lowestError = std::min(lowestError, f.meanSquaredErrorM2);
  }
  for (const ShapeFit& f : report.fits) {  // the simplest within 10 % of the lowest error
    if (acceptable(f) && f.meanSquaredErrorM2 <= 1.1 * lowestError) {
      report.recommended = f.type;
      break;
    }
  }
  core::reportProgress(progress, 1.0, "fitting shapes: done");
  return report;
}

}  // namespace pcan::segmentation
