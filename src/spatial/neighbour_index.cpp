#include "spatial/neighbour_index.h"

#include <algorithm>
#include <cmath>

namespace pcan::spatial {

std::vector<Neighbour> NeighbourIndex::knn(const Eigen::Vector3f& query, std::size_t k) const {
  k = std::min(k, pointCount());
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  const std::size_t n = knn(query, k, ids.data(), d.data());
  std::vector<Neighbour> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {ids[i], d[i]};
  return out;
}

std::vector<Neighbour> NeighbourIndex::radius(const Eigen::Vector3f& query, float radiusM) const {
  std::vector<Neighbour> out;
  radius(query, radiusM, out, true);
  return out;
}

std::size_t NeighbourIndex::knnStep(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                                    NearbyWalk& walk) const {
  walk.distances.resize(k);
  std::size_t found = 0;
  if (walk.lastReach >= 0) {  // room for float rounding in the bound
    const float reach = (walk.lastReach + (query - walk.last).norm()) * (1 + 1e-5f) + 1e-6f;
    found = knnNear(query, k, reach * reach, ids, walk.distances.data(), walk.hint);
  }
  // No bound yet, or too few points within it.
  if (found < k) found = knnNear(query, k, kNoBound, ids, walk.distances.data(), walk.hint);
  walk.last = query;
  walk.lastReach =
      found == k && k > 0 ? std::sqrt(*std::max_element(walk.distances.begin(), walk.distances.end())) : -1;
  return found;
}

void NeighbourIndex::knnAlong(std::span<const Eigen::Vector3f> queries, std::size_t k, std::uint32_t* ids,
                              std::uint32_t* counts, NearbyWalk& walk) const {
  for (std::size_t j = 0; j < queries.size(); ++j) {
    counts[j] = static_cast<std::uint32_t>(knnStep(queries[j], k, ids + j * k, walk));
  }
}

}  // namespace pcan::spatial
