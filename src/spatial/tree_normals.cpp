// Plane fits over k-d tree neighbourhoods (neighbourhood_normals.h): the k nearest points, or all
// within a radius (thinned evenly to maxNeighbours); where the k nearest span less than the
// minimum radius, all within the minimum radius (thinned the same way).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/point_flags.h"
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

namespace {

// The fit of point i from the octree's own queries: the k nearest, or the floor's ball thinned.
PlaneFit fitFromOctree(const core::PointCloud& cloud, const Octree& octree, std::uint32_t i, std::size_t k,
                       float floor, std::size_t cap) {
  const core::Vec3f& p = cloud.positions[i];
  const Eigen::Vector3f q(p.x, p.y, p.z);
  if (!q.allFinite()) return {};
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  const std::size_t found = octree.knn(q, k, ids.data(), d.data());
  if (floor > 0 && found == k && d[k - 1] <= floor * floor) {
    std::vector<Neighbour> ball;
    octree.radius(q, floor, ball, false);
    return fitThinned(p, ball.size(), cap, [&](std::size_t j) { return cloud.positions[ball[j].id]; });
  }
  return fitThinned(p, found, found, [&](std::size_t j) { return cloud.positions[ids[j]]; });
}

// The octree cut into chunks of at most maxPoints points: nodes no larger, whose parents are.
std::vector<std::uint32_t> chunksOf(const Octree& octree, std::uint32_t maxPoints) {
  std::vector<std::uint32_t> chunks, pending{0};
  const std::span<const Octree::Node> nodes = octree.nodes();
  while (!pending.empty()) {
    const std::uint32_t at = pending.back();
    pending.pop_back();
    const Octree::Node& node = nodes[at];
    if (node.pointCount() == 0) continue;
    if (node.pointCount() <= maxPoints || node.isLeaf()) {
      chunks.push_back(at);
      continue;
    }
    for (std::uint32_t c = 0; c < node.childCount; ++c) pending.push_back(node.firstChild + c);
  }
  return chunks;
}

// The points around a chunk: its own first, then those within `margin` of its box.
std::vector<std::uint32_t> chunkAndMargin(const core::PointCloud& cloud, const Octree& octree,
                                          const Octree::Node& node, float margin) {
  const std::span<const std::uint32_t> own = octree.order().subspan(node.begin, node.pointCount());
  std::vector<std::uint32_t> ids(own.begin(), own.end());
  if (!node.bounds.min.allFinite() || !node.bounds.max.allFinite()) return ids;
  core::ScopedPointFlags isOwn(cloud.pointCount());
  for (std::uint32_t i : own) isOwn->set(i);
  std::vector<std::uint32_t> around;
  const Eigen::Vector3f grow = Eigen::Vector3f::Constant(margin);
  octree.boxQuery({node.bounds.min - grow, node.bounds.max + grow}, around);
  for (std::uint32_t i : around) {
    if (!isOwn->test(i)) ids.push_back(i);
  }
  isOwn->reset(own);
  return ids;
}

// The curvature of one chunk's points, over a k-d tree of the chunk and its margin: twice the
// widest 16-nearest reach of a sample of its points, at least the floor. A point whose neighbours
// reach beyond the margin is fitted again from the octree, so the answer never depends on it.
void fitChunk(const core::PointCloud& cloud, const Octree& octree, const Octree::Node& node, std::size_t k,
              float floor, std::size_t cap, core::Array<float>& curvature) {
  const std::span<const std::uint32_t> own = octree.order().subspan(node.begin, node.pointCount());
  float margin = floor;
  for (std::size_t s = 0; s < own.size(); s += std::max<std::size_t>(1, own.size() / 32)) {
    const core::Vec3f& p = cloud.positions[own[s]];
    if (!std::isfinite(p.x + p.y + p.z)) continue;
    const auto near = octree.knn(Eigen::Vector3f(p.x, p.y, p.z), k);
    if (!near.empty()) margin = std::max(margin, 2 * std::sqrt(near.back().squaredDistanceM2));
  }
  const std::vector<std::uint32_t> ids = chunkAndMargin(cloud, octree, node, margin);
  std::vector<std::uint8_t> again(own.size(), 1);
  if (ids.size() <= 4 * own.size() + 65536) {  // else a chunk of scattered points: no gathering
    core::PointCloud near;
    near.positions.resize(ids.size());
    for (std::size_t j = 0; j < ids.size(); ++j) near.positions[j] = cloud.positions[ids[j]];
    const KdTree tree(near);
    const float reach = margin * margin;
    forEachBlock(tree.indexedCount(), 4096, nullptr, "", 0, 0, [&](std::size_t begin, std::size_t end) {
      tree.knnOfIndexed(begin, end, k, floor, cap,
                        [&](std::uint32_t j, std::span<const Neighbour> neighbours, std::span<const core::Vec3f> positions) {
                          // The tree leaves non-finite points out: they stay marked, the octree gives them 0.
                          if (j >= own.size() || std::any_of(neighbours.begin(), neighbours.end(), [&](const Neighbour& n) {
                                return n.squaredDistanceM2 > reach;
                              })) {
                            return;  // a margin's point is fitted with its own chunk
                          }
                          curvature[own[j]] =
                              fitThinned(near.positions[j], positions.size(), cap, [&](std::size_t m) { return positions[m]; })
                                  .curvature;
                          again[j] = 0;
                        });
    });
  }
  for (std::size_t j = 0; j < own.size(); ++j) {
    if (again[j]) curvature[own[j]] = fitFromOctree(cloud, octree, own[j], k, floor, cap).curvature;
  }
}

}  // namespace

bool fitOctreeCurvature(const core::PointCloud& cloud, const Octree& octree, const TreeParameters& parameters,
                        core::Array<float>& curvature, core::ProgressSink* progress) {
  const auto k = static_cast<std::size_t>(parameters.neighbourCount);
  const auto cap = static_cast<std::size_t>(parameters.maxNeighbours);
  const auto floor = static_cast<float>(parameters.minimumRadius);
  constexpr std::uint32_t kChunkPoints = 1u << 18;  // its k-d tree: 4 MB
  curvature.resize(cloud.pointCount());
  std::size_t done = 0;
  for (std::uint32_t at : chunksOf(octree, kChunkPoints)) {
    const Octree::Node& node = octree.nodes()[at];
    fitChunk(cloud, octree, node, k, floor, cap, curvature);
    done += node.pointCount();
    core::reportProgress(progress, 0.95 * static_cast<double>(done) / static_cast<double>(cloud.pointCount()),
                         "estimating curvature");
    if (core::cancelRequested(progress)) return false;
  }
  return true;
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
