#include "spatial/normal_estimation.h"

#include <cmath>
#include <vector>

#include "spatial/neighbourhood_normals.h"
#include "spatial/normal_orientation.h"
#include "spatial/octree.h"
#include "spatial/parallel_blocks.h"

namespace pcan::spatial {

core::Status NormalOptions::validate() const {
  auto bad = [](const std::string& what) { return core::makeError(core::ErrorCode::InvalidArgument, what); };
  if (neighbourCount < 3) return bad("normals need at least 3 neighbours, got " + std::to_string(neighbourCount));
  if (radius && !(*radius > 0 && std::isfinite(*radius))) return bad("the normal radius must be a positive length");
  if (minimumRadius && !(*minimumRadius >= 0 && std::isfinite(*minimumRadius))) {
    return bad("the minimum normal radius must be zero or a positive length");
  }
  if (maxNeighbours < 3) return bad("maxNeighbours must be at least 3");
  return {};
}

namespace {

// Points know their scanner and pixel: every scan index names a map and every row and col lies in
// it (a PLY written from scans keeps scan, row and col but comes without its maps).
bool hasScanners(const core::Dataset& d) {
  const core::PointCloud& c = d.cloud;
  if (!c.hasScanGrid() || d.maps.empty()) return false;
  for (std::size_t i = 0; i < c.pointCount(); ++i) {
    const std::size_t m = c.scanIndex[i];
    if (m >= d.maps.size() || c.row[i] >= d.maps[m].rows || c.col[i] >= d.maps[m].cols) return false;
  }
  return true;
}

// The window half-size whose (2h + 1)^2 candidate pixels are about 3k: 16 -> 3 (49 pixels).
int halfWindowFor(int k) {
  return std::clamp(static_cast<int>(std::lround((std::sqrt(3.0 * k) - 1) / 2)), 1, 5);
}

core::Status cancelled() {
  return core::makeError(core::ErrorCode::Cancelled, "normal estimation cancelled");
}

// Flips each normal toward the scanner of its point, or toward the viewpoint; points without
// either keep their sign. A poor fit (no plane) faces the viewer.
void orientTowardViewers(const core::Dataset& dataset, bool byScanner, const NormalOptions& o,
                         detail::FittedNormals& fitted) {
  const core::PointCloud& cloud = dataset.cloud;
  std::vector<Eigen::Vector3f> scanners;
  for (const auto& m : dataset.maps) scanners.push_back((m.viewpoint - cloud.origin).cast<float>());
  const std::optional<Eigen::Vector3f> fixed =
      o.viewpoint ? std::optional<Eigen::Vector3f>((*o.viewpoint - cloud.origin).cast<float>()) : std::nullopt;
  if (!byScanner && !fixed) return;
  forEachBlock(cloud.pointCount(), 1 << 16, nullptr, "", 0, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const core::Vec3f& p = cloud.positions[i];
      const Eigen::Vector3f toViewer =
          (byScanner ? scanners[cloud.scanIndex[i]] : *fixed) - Eigen::Vector3f(p.x, p.y, p.z);
      Eigen::Vector3f n(fitted.normals[i].x, fitted.normals[i].y, fitted.normals[i].z);
      if (fitted.poorFit[i]) n = toViewer.normalized();
      if (n.dot(toViewer) < 0) n = -n;
      fitted.normals[i] = {n.x(), n.y(), n.z()};
    }
  });
}

std::size_t countPoorFits(const detail::FittedNormals& f) {
  std::size_t poor = 0;
  for (std::uint8_t p : f.poorFit) poor += p;
  return poor;
}

// Tree neighbourhoods over `points` (positions only are used), then propagation when asked.
core::Status fitOverTree(const core::PointCloud& points, const KdTree& tree, const NormalOptions& o, bool propagate,
                         NormalReport& report, detail::FittedNormals& fitted) {
  report.noiseEstimateM = detail::estimateTreeNoise(points, tree, o.neighbourCount);
  report.minimumRadiusM = o.minimumRadius ? *o.minimumRadius : kAutoRadiusPerNoise * report.noiseEstimateM;
  const detail::TreeParameters parameters{o.neighbourCount, o.radius.value_or(0.0), report.minimumRadiusM,
                                          o.maxNeighbours};
  if (!detail::fitTreeNormals(points, tree, parameters, fitted, o.progress)) return cancelled();
  if (!propagate) return {};
  // Propagation works on a copy so that a cancel leaves the cloud as it was.
  core::PointCloud oriented;
  oriented.positions = points.positions;
  oriented.normals = std::move(fitted.normals);
  core::ProgressRange stage(o.progress, 0.9, 1.0);
  auto r = orientNormalsByPropagation(oriented, tree, o.neighbourCount, o.progress ? &stage : nullptr);
  if (!r) return r.error();
  fitted.normals = std::move(oriented.normals);
  report.components = r.value().components;
  return {};
}

// The same over a Morton-sorted copy with its own tree: the fits then read and write each point's
// entries in about the tree's order instead of at random (a shuffled 1 M cloud: 0.48 s instead of
// 0.63 s with a tree over the cloud as it is).
core::Status fitOverSortedCopy(const core::PointCloud& cloud, const NormalOptions& o, bool propagate,
                               NormalReport& report, detail::FittedNormals& fitted) {
  core::reportProgress(o.progress, 0.0, "sorting points spatially");
  const core::Array<std::uint32_t> order = mortonOrder(cloud);
  core::PointCloud sorted;
  sorted.positions.resize(cloud.pointCount());
  for (std::size_t i = 0; i < order.size(); ++i) sorted.positions[i] = cloud.positions[order[i]];
  core::reportProgress(o.progress, 0.0, "building k-d tree");
  const KdTree tree(sorted);
  detail::FittedNormals inSortedOrder;
  if (auto s = fitOverTree(sorted, tree, o, propagate, report, inSortedOrder); !s) return s;
  fitted.normals.resize(order.size());
  fitted.curvature.resize(order.size());
  fitted.poorFit.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    fitted.normals[order[i]] = inSortedOrder.normals[i];
    fitted.curvature[order[i]] = inSortedOrder.curvature[i];
    fitted.poorFit[order[i]] = inSortedOrder.poorFit[i];
  }
  return {};
}

core::Result<NormalReport> estimateWith(core::Dataset& dataset, const KdTree* tree, const NormalOptions& o) {
  if (auto s = o.validate(); !s) return s.error();
  core::PointCloud& cloud = dataset.cloud;
  if (tree && tree->pointCount() != cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the k-d tree was built over another cloud");
  }
  NormalReport report;
  detail::FittedNormals fitted;
  const bool scanners = hasScanners(dataset);  // one pass over the points, used four times
  const bool propagate = !scanners && !o.viewpoint && o.propagateOrientation && cloud.pointCount() > 0;
  if (scanners && o.useScanGrid && !o.radius) {
    report.neighbourhood = NeighbourhoodKind::ScanGrid;
    report.noiseEstimateM = detail::estimateGridNoise(dataset);
    report.minimumRadiusM = o.minimumRadius ? *o.minimumRadius : kAutoRadiusPerNoise * report.noiseEstimateM;
    if (!detail::fitGridNormals(
            dataset,
            {halfWindowFor(o.neighbourCount), static_cast<std::size_t>(o.neighbourCount), report.minimumRadiusM,
             detail::estimateGridRangeNoise(dataset), o.minimumRadius ? 0.0 : kAutoRadiusPerNoise},
            fitted, o.progress)) {
      return cancelled().error();
    }
  } else {
    report.neighbourhood = o.radius ? NeighbourhoodKind::Radius : NeighbourhoodKind::KNearest;
    auto s = tree ? fitOverTree(cloud, *tree, o, propagate, report, fitted)
                  : fitOverSortedCopy(cloud, o, propagate, report, fitted);
    if (!s) return s.error();
  }
  report.poorFits = countPoorFits(fitted);
  orientTowardViewers(dataset, scanners, o, fitted);
  report.orientation = scanners      ? OrientationKind::TowardScanners
                       : o.viewpoint ? OrientationKind::TowardViewpoint
                       : propagate   ? OrientationKind::Propagated
                                     : OrientationKind::Unoriented;
  cloud.normals = std::move(fitted.normals);
  cloud.curvature = std::move(fitted.curvature);
  core::reportProgress(o.progress, 1.0, "estimating normals");
  return report;
}

}  // namespace

core::Result<NormalReport> estimateNormals(core::Dataset& dataset, const NormalOptions& options) {
  return estimateWith(dataset, nullptr, options);
}

core::Result<NormalReport> estimateNormals(core::Dataset& dataset, const KdTree& tree, const NormalOptions& options) {
  return estimateWith(dataset, &tree, options);
}

core::Result<core::Array<float>> estimateCurvature(const core::PointCloud& cloud, const Octree& octree,
                                                   const NormalOptions& o) {
  if (auto s = o.validate(); !s) return s.error();
  if (o.radius) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the curvature estimate takes k nearest neighbourhoods, not a radius");
  }
  if (octree.pointCount() != cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the octree was built over another cloud");
  }
  const double noise = detail::estimateTreeNoise(cloud, octree, o.neighbourCount);
  const detail::TreeParameters parameters{o.neighbourCount, o.radius.value_or(0.0),
                                          o.minimumRadius ? *o.minimumRadius : kAutoRadiusPerNoise * noise,
                                          o.maxNeighbours};
  core::Array<float> curvature;
  if (!detail::fitOctreeCurvature(cloud, octree, parameters, curvature, o.progress)) return cancelled().error();
  core::reportProgress(o.progress, 1.0, "estimating curvature");
  return curvature;
}

}  // namespace pcan::spatial
