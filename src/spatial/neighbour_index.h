#pragma once
// NeighbourIndex: k-nearest and radius queries over a cloud's positions, whichever structure
// answers them: the k-d tree (its own copy of the positions, fastest) or the octree (the cloud's
// positions in place, no memory of its own: what the window uses at 100 M points, issue 16).
// Coordinates are the cloud's local float offsets, metres. Thread safety: concurrent queries.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "spatial/neighbour.h"

namespace pcan::spatial {

inline constexpr float kNoBound = std::numeric_limits<float>::infinity();

// Where a caller's last query ended (the octree: the path from the root to the leaf it reached
// first), so that a query near the last one can start there instead of at the root. One per
// thread, for one index; a fresh one holds nothing.
struct SearchHint {
  std::array<std::uint32_t, 22> path{};  // a node of each depth, 0 (the root) to 21 at most
  std::uint8_t length = 0;
};

// A thread's walk through a sequence of queries each near the last (a growth's frontier, a
// neighbourhood at a time): where its last query was, that query's k-th distance, where its search
// ended, and the scratch an index keeps for it. One per thread, for one index; a fresh one holds
// nothing, and any later sequence may continue it.
struct NearbyWalk {
  SearchHint hint;
  Eigen::Vector3f last = Eigen::Vector3f::Zero();
  float lastReach = -1;  // the last query's k-th distance, metres; < 0: none
  std::vector<float> distances;
  // The octree's candidates for a block of queries: their coordinates, ids and distances.
  std::vector<float> x, y, z, candidateDistances;
  std::vector<std::uint32_t> candidates, below;
};

class NeighbourIndex {
 public:
  virtual ~NeighbourIndex() = default;

  // Of the cloud it was built over, finite or not.
  [[nodiscard]] virtual std::size_t pointCount() const = 0;
  // The k nearest finite points to `query` into caller buffers of k entries, nearest first (ties
  // in any order); the count found.
  virtual std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                          float* squaredDistances) const = 0;
  // The same among the points whose squared distance is below squaredBound: fewer than k when
  // fewer lie there. A caller that knows a bound on the k-th distance lets the search prune from
  // its start: for a query near the last one, the last one's k-th distance plus the step between
  // them (the triangle inequality), as a growth asks (a quarter less time a query).
  virtual std::size_t knnWithin(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                                float* squaredDistances) const = 0;
  // The same in any order (the farthest not necessarily last), the search maybe starting where the
  // hint says the caller's last query ended, and the hint updated: for a growth's queries, one
  // after another nearby. In the octree at 100 M points, the walk from the root, the heap and the
  // sort of the answer were a quarter of such a query (issue 16). An index without hints of its own
  // answers knnWithin.
  virtual std::size_t knnNear(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                              float* squaredDistances, SearchHint& hint) const {
    (void)hint;
    return knnWithin(query, k, squaredBound, ids, squaredDistances);
  }
  // The k nearest (any order) of each query of a sequence whose queries lie near the ones before:
  // the j-th query's into ids[j * k, +k), their count (below k only where the cloud holds fewer
  // finite points) in counts[j]; the same points as knn() gives but where distances tie. By default
  // a knnNear each, bounded by the last query's k-th distance plus the step between them (the
  // triangle inequality). The octree answers a run of nearby queries from one gathering of the
  // points around them (issue 16: a 106 M-point table top's click 103 -> 62-68 ms).
  virtual void knnAlong(std::span<const Eigen::Vector3f> queries, std::size_t k, std::uint32_t* ids,
                        std::uint32_t* counts, NearbyWalk& walk) const;
  // Every point within radiusM of `query` (distance <= radiusM) into a caller's vector (reused
  // across calls), nearest first only when asked.
  virtual void radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
                      bool sortByDistance) const = 0;

  // The same, allocating.
  [[nodiscard]] std::vector<Neighbour> knn(const Eigen::Vector3f& query, std::size_t k) const;
  [[nodiscard]] std::vector<Neighbour> radius(const Eigen::Vector3f& query, float radiusM) const;  // nearest first

 protected:
  // One step of a walk: the k nearest of `query` by knnNear, bounded as knnAlong says, the walk
  // moved on to it; the count found.
  std::size_t knnStep(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids, NearbyWalk& walk) const;
};

}  // namespace pcan::spatial
