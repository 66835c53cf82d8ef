#include "segmentation/shape_fitting.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/primitive_geometry.h"
#include "segmentation/cylinder_seed.h"
#include "segmentation/efficient_ransac.h"
#include "segmentation/primitive_refit.h"
#include "spatial/kd_tree.h"
#include "spatial/normal_estimation.h"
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

// The residual of p from a quadric height field h = c0 + c1 u + c2 v + c3 u^2 + c4 uv + c5 v^2
// over its neighbours, in the frame of their plane (normal h), divided by sqrt(1 - leverage): a
// plane's residual holds the surface's curvature too (on a ring 5 cm thick it is five times the
// noise), a quadric's does not to second order, and the leverage correction makes it unbiased
// (the fit passes closer to p than the surface does). Empty where the neighbours do not determine
// the quadric (all on one or two scan lines).
std::optional<double> quadricResidual(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& near,
                                      const Eigen::Vector3d& normal) {
  if (near.size() < 10) return std::nullopt;
  const Eigen::Vector3d u = normal.unitOrthogonal(), v = normal.cross(u);
  double scale = 0;
  for (const auto& q : near) scale = std::max(scale, (q - p).norm());
  if (!(scale > 0)) return std::nullopt;
  const auto row = [&](const Eigen::Vector3d& q) {
    const double a = (q - p).dot(u) / scale, b = (q - p).dot(v) / scale;
    return (Eigen::Matrix<double, 1, 6>() << 1, a, b, a * a, a * b, b * b).finished();
  };
  Eigen::MatrixXd design(static_cast<Eigen::Index>(near.size()), 6);
  Eigen::VectorXd height(static_cast<Eigen::Index>(near.size()));
  for (std::size_t k = 0; k < near.size(); ++k) {
    design.row(static_cast<Eigen::Index>(k)) = row(near[k]);
    height[static_cast<Eigen::Index>(k)] = (near[k] - p).dot(normal);
  }
  const Eigen::Matrix<double, 6, 6> gram = design.transpose() * design;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(gram);
  if (solver.info() != Eigen::Success || solver.rcond() < 1e-9) return std::nullopt;
  const Eigen::Matrix<double, 6, 1> c = solver.solve(design.transpose() * height);
  const Eigen::Matrix<double, 1, 6> at = row(p);
  const double leverage = at * solver.solve(at.transpose());
  if (!(leverage < 0.9)) return std::nullopt;
  return std::abs(at * c) / std::sqrt(1 - leverage);  // p's height is 0
}

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The selection's noise and point spacing over a sample of points. The noise: for 10 and for 16
// nearest neighbours, the median quadric residual x 1.4826, the smaller of the two (the curvature
// left over shrinks with the neighbourhood: on a ring 5 cm thick, seen with 2.5 cm between
// points, 16 neighbours wrap a quarter of the way round it); where too few samples have a
// quadric, the residual from the plane of the 16 nearest. The spacing: the median distance to
// the nearest other point.
// `tree` is built over the same positions as `selected`.
void measure(const core::PointCloud& selected, const spatial::KdTree& tree, double& noise, double& spacing) {
  constexpr std::array<std::size_t, 2> kScales{10, 16};
  std::vector<double> planeResiduals, gaps;
  std::array<std::vector<double>, kScales.size()> quadricResiduals;
  const std::size_t n = selected.pointCount(), step = std::max<std::size_t>(1, n / 2000);
  const auto at = [&](std::uint32_t i) {
    const core::Vec3f& q = selected.positions[i];
    return Eigen::Vector3d(q.x, q.y, q.z);
  };
  std::vector<Eigen::Vector3d> around;
  for (std::size_t i = 0; i < n; i += step) {
    const core::Vec3f& p = selected.positions[i];
    const Eigen::Vector3d here = at(static_cast<std::uint32_t>(i));
    for (std::size_t s = kScales.size(); s-- > 0;) {  // 16 first: its plane is the fallback
      const auto near = tree.knn({p.x, p.y, p.z}, kScales[s]);
      if (near.size() < 5) break;
      spatial::ScatterAccumulator scatter(p);
      for (const auto& q : near) scatter.add(selected.positions[q.id]);
      const spatial::PlaneFit fit = scatter.fit();
      if (!fit.valid) continue;
      const Eigen::Vector3d normal = fit.normal.cast<double>().normalized();
      if (s + 1 == kScales.size()) {
        gaps.push_back(std::sqrt(near[1].squaredDistanceM2));
        planeResiduals.push_back(std::abs(normal.dot(here - scatter.mean())));
      }
      around.clear();
      for (const auto& q : near) around.push_back(at(q.id));
      if (const auto r = quadricResidual(here, around, normal)) quadricResiduals[s].push_back(*r);
    }
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (std::vector<double>& r : quadricResiduals) {
    if (r.size() >= 10) smallest = std::min(smallest, median(r));
  }
  noise = 1.4826 * (std::isfinite(smallest) ? smallest : median(planeResiduals));
  spacing = median(gaps);
}

// CGAL's shape from its minimal sample, made a least-squares fit: refitted to its members, which
// are then chosen again, twice: those within epsilon of the surface, whatever their estimated
// normals (on a part a few point spacings across, a ring's or a chair leg's, those are smoothed
// over neighbourhoods wider than its curvature and miss the surface's by 30 degrees or more;
// RANSAC has already used them). A cone whose axis CGAL points the other way is turned first (the
// surface of one nappe depends on it).
void refine(ShapeFit& fit, std::vector<std::uint32_t>& members, const std::vector<Eigen::Vector3d>& points,
            double epsilon) {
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
      if (std::abs(core::primitiveSignedDistance(fit.primitive, points[i])) <= epsilon) {
        again.push_back(static_cast<std::uint32_t>(i));
      }
    }
    if (again.size() < 10) break;
    members.swap(again);
  }
}

// The members a shape ends with: `fit.primitive` refined from `members` (refine()), then its
// coverage, error, inliers (as point ids) and every selected point's distance.
void finish(ShapeFit& fit, std::vector<std::uint32_t> members, const std::vector<Eigen::Vector3d>& global,
            const std::vector<std::uint32_t>& selection, double epsilon) {
  refine(fit, members, global, epsilon);
  const std::size_t n = global.size();
  fit.coverage = static_cast<double>(members.size()) / static_cast<double>(n);
  fit.distances.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    fit.distances[i] = static_cast<float>(std::abs(core::primitiveSignedDistance(fit.primitive, global[i])));
  }
  double sum = 0;
  fit.inliers.clear();
  for (std::uint32_t m : members) {
    sum += double{fit.distances[m]} * fit.distances[m];
    fit.inliers.push_back(selection[m]);
  }
  fit.meanSquaredErrorM2 = members.empty() ? 0 : sum / static_cast<double>(members.size());
  std::sort(fit.inliers.begin(), fit.inliers.end());
}

// The cylinder seeded without normals (cylinder_seed.h), where it covers more than RANSAC's, or
// as much with a smaller error: RANSAC's candidates all miss a part a few point spacings across.
void tryCylinderSeed(ShapeFit& fit, const std::vector<Eigen::Vector3d>& global,
                     const std::vector<std::uint32_t>& selection, double epsilon) {
  std::vector<Eigen::Vector3d> subset;  // an even 3 000 at most, as refine() takes
  const std::size_t step = std::max<std::size_t>(1, global.size() / 3000);
  for (std::size_t k = 0; k < global.size(); k += step) subset.push_back(global[k]);
  const auto seed = detail::seedCylinder(subset);
  if (!seed) return;
  ShapeFit seeded;
  seeded.type = core::PrimitiveType::Cylinder;
  seeded.primitive = *seed;
  seeded.found = true;
  std::vector<std::uint32_t> members;
  for (std::size_t i = 0; i < global.size(); ++i) {
    if (std::abs(core::primitiveSignedDistance(*seed, global[i])) <= epsilon) {
      members.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (members.size() < 10) return;
  finish(seeded, std::move(members), global, selection, epsilon);
  const bool better = seeded.coverage > fit.coverage ||
                      (seeded.coverage == fit.coverage && seeded.meanSquaredErrorM2 < fit.meanSquaredErrorM2);
  if (!fit.found || better) fit = std::move(seeded);
}

// Why the points cannot show which primitive they are, measured from them alone: fewer than 20,
// or fewer than 2.5 point spacings across (the width of an even strip with the points' variance
// across their longest direction, over the median distance to the nearest point): a chair leg
// 3 cm thick seen two points wide fits a plane and cylinders of any radius alike (at 1.6 to 2.1
// spacings the simulated legs' radii came out 40 % to 100 % off; from 2.6 on within 3 mm).
std::optional<std::string> whyTooThin(const std::vector<Eigen::Vector3d>& global, double spacing) {
  if (global.size() < 20) return "fewer than 20 points";
  const double across = std::sqrt(12 * detail::principalSpread(global).variancesM2[1]);
  if (across < 2.5 * spacing) {
    char why[96];
    std::snprintf(why, sizeof why, "%.1f point spacings across (fewer than 2.5)", across / spacing);
    return std::string(why);
  }
  return std::nullopt;
}

}  // namespace

const ShapeFit* FitReport::fit(core::PrimitiveType type) const {
  for (const ShapeFit& f : fits) {
    if (f.type == type) return &f;
  }
  return nullptr;
}

// The selection's normals estimated again from its own points (k nearest among them, turned to
// agree with the cloud's): a neighbourhood of the whole cloud takes in the floor under a leg or the
// table under a ring, and how an estimator treats such edges must not decide the shape.
// `own` holds the selection's positions alone, `tree` is built over them.
void useOwnNormals(core::PointCloud& selected, core::Dataset& own, const spatial::KdTree& tree) {
  const std::vector<core::Vec3f> given(selected.normals.begin(), selected.normals.end());
  spatial::NormalOptions options;
  options.neighbourCount = 10;
  options.minimumRadius = 0;
  options.propagateOrientation = false;
  if (!spatial::estimateNormals(own, tree, options)) return;
  for (std::size_t i = 0; i < given.size(); ++i) {
    core::Vec3f n = own.cloud.normals[i];
    if (n.x * given[i].x + n.y * given[i].y + n.z * given[i].z < 0) n = {-n.x, -n.y, -n.z};
    selected.normals[i] = n;
  }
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
  // The selection's own neighbours, one tree for its normals and its noise.
  core::Dataset own;
  own.cloud.origin = selected.origin;
  own.cloud.positions = selected.positions;
  const spatial::KdTree tree(own.cloud);
  useOwnNormals(selected, own, tree);
  double spacing = 0;
  measure(selected, tree, report.noiseM, spacing);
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
    if (fit.found) finish(fit, std::move(bestMembers), global, report.selection, report.epsilonM);
    if (fit.type == core::PrimitiveType::Cylinder) tryCylinderSeed(fit, global, report.selection, report.epsilonM);
    report.fits.push_back(std::move(fit));
  }
  report.quadric = fitQuadric(global);
  report.whyNoRecommendation = whyTooThin(global, spacing);
  if (report.whyNoRecommendation) {
    core::reportProgress(progress, 1.0, "fitting shapes: done");
    return report;
  }
  double bestCoverage = 0, lowestError = std::numeric_limits<double>::infinity();
  for (const ShapeFit& f : report.fits) bestCoverage = std::max(bestCoverage, f.coverage);
  const auto acceptable = [&](const ShapeFit& f) {
    return f.found && f.coverage >= o.minCoverage && f.coverage >= 0.6 * bestCoverage;
  };
  for (const ShapeFit& f : report.fits) {
    if (acceptable(f)) lowestError = std::min(lowestError, f.meanSquaredErrorM2);
  }
  // The simplest within 10 % of the lowest error, or within two standard deviations of a mean of
  // n squared Gaussian residuals, 2 sqrt(2 / n), where that is more: on a flat patch of 22 points
  // a cylinder's extra parameters buy it 20 % less error.
  const double margin = std::max(0.1, 2 * std::sqrt(2.0 / static_cast<double>(n)));
  for (const ShapeFit& f : report.fits) {
    if (acceptable(f) && f.meanSquaredErrorM2 <= (1 + margin) * lowestError) {
      report.recommended = f.type;
      break;
    }
  }
  core::reportProgress(progress, 1.0, "fitting shapes: done");
  return report;
}

}  // namespace pcan::segmentation
