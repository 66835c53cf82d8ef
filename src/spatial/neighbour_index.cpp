#include "spatial/neighbour_index.h"

#include <algorithm>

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

}  // namespace pcan::spatial
