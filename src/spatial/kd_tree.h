#pragma once
// KdTree: k-nearest-neighbour and radius queries over a PointCloud's positions (issue 3).
//
// Wraps nanoflann, which reads the cloud's position array in place through an adaptor (no copy);
// no nanoflann type leaves this header. Coordinates are the cloud's local float offsets, metres.
//
// Lifetime: the cloud must outlive the tree and its positions must not change while it exists.
// Thread safety: any number of concurrent queries; building is single-threaded (nanoflann 1.4).

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/point_cloud.h"

namespace pcan::spatial {

struct Neighbour {
  std::uint32_t id;  // index into the cloud
  float squaredDistanceM2;
  friend bool operator==(const Neighbour&, const Neighbour&) = default;
};

class KdTree {
 public:
  // Builds over all points of `cloud`. leafSize: points per leaf (10..32 are all reasonable).
  explicit KdTree(const core::PointCloud& cloud, int leafSize = 16);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  [[nodiscard]] std::size_t pointCount() const;

  // The min(k, pointCount()) nearest points to `query`, nearest first (ties in any order).
  // Example: points (0,0,0), (1,0,0), (5,0,0); knn((0.9,0,0), 2) -> ids 1, 0 at 0.01 and 0.81 m².
  [[nodiscard]] std::vector<Neighbour> knn(const Eigen::Vector3f& query, std::size_t k) const;
  // The same into caller-owned buffers of at least k entries (no allocation: for hot loops).
  std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids, float* squaredDistances) const;
  // Every point within radiusM of `query` (distance <= radiusM), nearest first.
  [[nodiscard]] std::vector<Neighbour> radius(const Eigen::Vector3f& query, float radiusM) const;
  // The same into a caller's vector (reused across calls: no allocation once it is large enough),
  // nearest first only when asked.
  void radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out, bool sortByDistance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace pcan::spatial
