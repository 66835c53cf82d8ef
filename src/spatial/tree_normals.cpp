// Plane fits over k-d tree neighbourhoods (neighbourhood_normals.h): the k nearest points, or all
// within a radius (thinned evenly to maxNeighbours); where the k nearest span less than the
// minimum radius, all within the minimum radius (thinned the same way).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "spatial/neighbourhood_normals.h"
#include "spatial/octree.h"
#include "spatial/parallel_blocks.h"
#include "spatial/plane_fit.h"

namespace pcan::spatial::detail {

namespace {

// Every step-th of the `count` found points, so that at most `cap` remain, spread over the whole
// ball (the points come leaf by leaf). positionOf(j): the j-th found point's position.
template <typename PositionOf>
PlaneFit fitThinned(const core::Vec3f& centre, std::size_t count, std::size_t cap, const PositionOf& positionOf) {
  ScatterAccumulator acc(centre);
  const double step = count > cap ? static_cast<double>(count) / static_cast<double>(cap) : 1.0;
  for (double at = 0; at < static_cast<double>(count); at += step) acc.add(positionOf(static_cast<std::size_t>(at)));
  return acc.fit();
}

}  // namespace

double noiseFromResiduals(std::vector<double>& residualVariances) {
  if (residualVariances.empty()) return 0;
  const auto middle = residualVariances.begin() + static_cast<std::ptrdiff_t>(residualVariances.size() / 2);
  std::nth_element(residualVariances.begin(), middle, residualVariances.end());
  return std::sqrt(*middle);
}

double estimateTreeNoise(const core::PointCloud& cloud, const NeighbourIndex& tree, int neighbourCount) {
  const auto k = static_cast<std::size_t>(std::max(neighbourCount, 8));
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  std::vector<double> residuals;
  const std::size_t every = std::max<std::size_t>(1, cloud.pointCount() / 20000);
  for (std::size_t i = 0; i < cloud.pointCount(); i += every) {
    const core::Vec3f& p = cloud.positions[i];
    const std::size_t found = tree.knn({p.x, p.y, p.z}, k, ids.data(), d.data());
    const PlaneFit f = fitThinned(p, found, found, [&](std::size_t j) { return cloud.positions[ids[j]]; });
    if (f.valid) residuals.push_back(f.residualVariance);
  }
  return noiseFromResiduals(residuals);
}

bool fitTreeNormals(const core::PointCloud& cloud, const KdTree& tree, const TreeParameters& parameters,
                    FittedNormals& out, core::ProgressSink* progress) {
  const std::size_t n = cloud.pointCount();
  out.normals.resize(n);
  out.curvature.resize(n);
  out.poorFit.resize(n);
  if (tree.indexedCount() < n) {  // points the tree left out (non-finite) get no fit
    std::fill(out.poorFit.begin(), out.poorFit.end(), std::uint8_t{1});
    std::fill(out.normals.begin(), out.normals.end(), core::Vec3f{0, 0, 1});
    std::fill(out.curvature.begin(), out.curvature.end(), 0.0f);
  }
  const auto k = static_cast<std::size_t>(parameters.neighbourCount);
  const auto cap = static_cast<std::size_t>(parameters.maxNeighbours);
  const auto floorRadius = static_cast<float>(parameters.minimumRadius);
  const auto radius = static_cast<float>(parameters.radius);
  auto store = [&](std::uint32_t i, const PlaneFit& fit) {
    out.normals[i] = {fit.normal.x(), fit.normal.y(), fit.normal.z()};
    out.curvature[i] = fit.curvature;
    out.poorFit[i] = fit.valid ? 0 : 1;
  };
  // Every point within `r` of point i, thinned evenly to cap.
  auto fitBall = [&](std::uint32_t i, float r, std::vector<Neighbour>& ball) {
    const core::Vec3f& p = cloud.positions[i];
    tree.radius({p.x, p.y, p.z}, r, ball, false);
    return fitThinned(p, ball.size(), cap, [&](std::size_t j) { return cloud.positions[ball[j].id]; });
  };
  return forEachBlock(
      tree.indexedCount(), 4096, progress, "estimating normals", 0.0, 0.9, [&](std::size_t begin, std::size_t end) {
        std::vector<Neighbour> ball;
        if (radius > 0) {
          const std::vector<std::uint32_t> order = tree.leafOrder(begin, end);
          for (std::uint32_t i : order) store(i, fitBall(i, radius, ball));
          return;
        }
        // The density floor: where the k nearest span less than it, every point
        // within it (thinned).
        tree.knnOfIndexed(begin, end, k, floorRadius, cap,
                          [&](std::uint32_t i, std::span<const Neighbour>, std::span<const core::Vec3f> positions) {
                            store(i, fitThinned(cloud.positions[i], positions.size(), cap,
                                                [&](std::size_t j) { return positions[j]; }));
                          });
      });
}

bool fitOctreeNormals(const core::PointCloud& cloud, const Octree& octree, const TreeParameters& parameters,
                      FittedNormals& out, core::ProgressSink* progress) {
  const std::size_t n = cloud.pointCount();
  out.normals.resize(n);
  out.curvature.resize(n);
  out.poorFit.resize(n);
  const auto k = static_cast<std::size_t>(parameters.neighbourCount);
  const auto cap = static_cast<std::size_t>(parameters.maxNeighbours);
  const auto floorRadius = static_cast<float>(parameters.minimumRadius);
  const auto radius = static_cast<float>(parameters.radius);
  const std::span<const std::uint32_t> order = octree.order();
  // In the octree's order, leaf by leaf: consecutive queries read the same leaves, in cache.
  return forEachBlock(order.size(), 4096, progress, "estimating normals", 0.0, 0.9,
                      [&](std::size_t begin, std::size_t end) {
    std::vector<Neighbour> ball;
    std::vector<std::uint32_t> ids(k);
    std::vector<float> d(k);
    for (std::size_t rank = begin; rank < end; ++rank) {
      const std::uint32_t i = order[rank];
      const core::Vec3f& p = cloud.positions[i];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      PlaneFit fit;
      std::size_t found = 0;
      if (radius <= 0 && q.allFinite()) found = octree.knn(q, k, ids.data(), d.data());
      // The density floor: where the k nearest span less than it, every point within it.
      const bool ballInstead = radius > 0 || (floorRadius > 0 && found == k && d[k - 1] <= floorRadius * floorRadius);
      if (ballInstead && q.allFinite()) {
        octree.radius(q, radius > 0 ? radius : floorRadius, ball, false);
        fit = fitThinned(p, ball.size(), cap, [&](std::size_t j) { return cloud.positions[ball[j].id]; });
      } else {
        fit = fitThinned(p, found, found, [&](std::size_t j) { return cloud.positions[ids[j]]; });
      }
      out.normals[i] = {fit.normal.x(), fit.normal.y(), fit.normal.z()};
      out.curvature[i] = fit.curvature;
      out.poorFit[i] = fit.valid ? 0 : 1;
    }
  });
}

void refitOverTree(const core::PointCloud& cloud, std::span<const std::uint8_t> refit, const TreeParameters& parameters,
                   double marginM, FittedNormals& out) {
  // One box per scan: the caps of different scans lie far apart, one box around all would hold
  // most of the cloud.
  std::vector<Eigen::AlignedBox3f> boxes;
  for (std::size_t i = 0; i < refit.size(); ++i) {
    if (refit[i] != 1) continue;
    const std::size_t scan = cloud.hasScanGrid() ? cloud.scanIndex[i] : 0;
    if (scan >= boxes.size()) boxes.resize(scan + 1);
    const core::Vec3f& p = cloud.positions[i];
    boxes[scan].extend(Eigen::Vector3f(p.x, p.y, p.z));
  }
  const auto margin = Eigen::Vector3f::Constant(static_cast<float>(marginM));
  for (auto& b : boxes) {
    if (!b.isEmpty()) b = Eigen::AlignedBox3f(b.min() - margin, b.max() + margin);
  }
  std::vector<std::uint8_t> isNear(cloud.pointCount(), 0);
  forEachBlock(cloud.pointCount(), 1 << 16, nullptr, "", 0, 0, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const core::Vec3f& p = cloud.positions[i];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      isNear[i] = refit[i] != 2 && std::any_of(boxes.begin(), boxes.end(), [&](const Eigen::AlignedBox3f& b) {
                    return !b.isEmpty() && b.contains(q);
                  });
    }
  });
  core::PointCloud near;
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    if (!isNear[i]) continue;
    near.positions.push_back(cloud.positions[i]);
    ids.push_back(static_cast<std::uint32_t>(i));
  }
  if (ids.empty()) return;
  const KdTree tree(near);
  FittedNormals fitted;
  if (!fitTreeNormals(near, tree, parameters, fitted, nullptr)) return;
  for (std::size_t j = 0; j < ids.size(); ++j) {
    if (refit[ids[j]] != 1) continue;
    out.normals[ids[j]] = fitted.normals[j];
    out.curvature[ids[j]] = fitted.curvature[j];
    out.poorFit[ids[j]] = fitted.poorFit[j];
  }
}

}  // namespace pcan::spatial::detail
