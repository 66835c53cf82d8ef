#pragma once
// KdTree: k-nearest-neighbour and radius queries over a PointCloud's positions (issue 3).
//
// The tree keeps its own copy of the positions (16 bytes a point) in leaf order, so queries read
// contiguous memory and the cloud may change or go away after the build (the tree then answers
// for the positions it was built on). Points with a non-finite coordinate are left out. Coordinates
// are the cloud's local float offsets, metres. kd_tree_build.cpp says how it splits and why it is
// not nanoflann's.
//
// Build: O(n log n), both halves of every big node in parallel on oneTBB's threads; about 0.04 s
// for 1 M points on two cores (docs/performance.md).
// Thread safety: any number of concurrent queries.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/point_cloud.h"
#include "spatial/neighbour_index.h"

namespace pcan::spatial {

class KdTree final : public NeighbourIndex {
 public:
  // Builds over all points of `cloud`. leafSize: points per leaf (10..32 are all reasonable).
  explicit KdTree(const core::PointCloud& cloud, int leafSize = 16);
  ~KdTree() override;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  [[nodiscard]] std::size_t pointCount() const override;  // of the cloud it was built on
  [[nodiscard]] std::size_t indexedCount() const;  // of them with finite coordinates
  // The indexed points' ids in the tree's own order, leaf by leaf: neighbouring entries are nearby
  // points, so running one query per point in this order keeps the tree's memory in cache.
  [[nodiscard]] std::vector<std::uint32_t> leafOrder() const;
  [[nodiscard]] std::vector<std::uint32_t> leafOrder(std::size_t beginRank, std::size_t endRank) const;

  // The min(k, indexedCount()) nearest points to `query`, nearest first (ties in any order), into
  // caller-owned buffers of at least k entries (no allocation: for hot loops); knn(query, k)
  // allocates. Example: points (0,0,0), (1,0,0), (5,0,0); knn((0.9,0,0), 2) -> ids 1, 0 at 0.01
  // and 0.81 m².
  using NeighbourIndex::knn;
  std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                  float* squaredDistances) const override;
  std::size_t knnWithin(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                        float* squaredDistances) const override;
  // The neighbours of every indexed point whose rank (index in leafOrder()) is in [beginRank,
  // endRank): its k nearest, the point itself included (at distance 0), or, where those all lie
  // within minimumRadiusM, every point within it (a density floor; 0: none). Balls of many more
  // than ballLimit points (0: no limit) may come as an even subset of them, of at least k and
  // about ballLimit or more points. visit(id, neighbours, positions) is called once a point, in
  // rank order, the neighbours in any order, positions[j] the position of neighbours[j]. The same
  // sets as knn() and radius() (ties at the k-th place aside), several times faster: the tree is
  // walked once for a leaf of queries, and each query then only measures the points gathered
  // near that leaf.
  using KnnVisitor = std::function<void(std::uint32_t id, std::span<const Neighbour> neighbours,
                                        std::span<const core::Vec3f> positions)>;
  void knnOfIndexed(std::size_t beginRank, std::size_t endRank, std::size_t k, float minimumRadiusM,
                    std::size_t ballLimit, const KnnVisitor& visit) const;
  // Every point within radiusM of `query` (distance <= radiusM) into a caller's vector (reused
  // across calls: no allocation once it is large enough), nearest first only when asked;
  // radius(query, radiusM) allocates, nearest first.
  using NeighbourIndex::radius;
  void radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
              bool sortByDistance) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace pcan::spatial
