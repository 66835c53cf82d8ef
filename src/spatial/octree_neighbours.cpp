// Octree's neighbour queries: depth first, the children nearest the query first, a child only
// when its tight box is nearer than the k-th nearest found so far (the box distance never exceeds
// the distance of a point inside it: float subtraction, squaring and addition never reverse an
// order). The leaves' points are read where the cloud keeps them.
#include <algorithm>
#include <array>
#include <cmath>

#include "spatial/kd_tree_search.h"
#include "spatial/octree.h"

namespace pcan::spatial {

namespace {

float boxDistance(const Aabb& box, const float q[3]) {
  float sum = 0;
  for (int d = 0; d < 3; ++d) {
    const float below = box.min[d] - q[d], above = q[d] - box.max[d];
    const float gap = below > 0 ? below : (above > 0 ? above : 0.0f);
    sum += gap * gap;
  }
  return sum;
}

template <typename Result>
void searchNode(std::span<const Octree::Node> nodes, std::span<const std::uint32_t> order,
                const core::Array<core::Vec3f>& positions, std::uint32_t at, const float q[3], Result& result) {
  const Octree::Node& node = nodes[at];
  if (node.isLeaf()) {
    for (std::uint32_t k = node.begin; k < node.end; ++k) __builtin_prefetch(&positions[order[k]]);
    for (std::uint32_t k = node.begin; k < node.end; ++k) {
      const core::Vec3f& p = positions[order[k]];
      const float dx = p.x - q[0], dy = p.y - q[1], dz = p.z - q[2];
      const float d = dx * dx + dy * dy + dz * dz;
      if (d < result.bound()) result.add(d, order[k]);
    }
    return;
  }
  std::array<std::pair<float, std::uint32_t>, 8> children;
  const std::uint32_t count = node.childCount;
  for (std::uint32_t c = 0; c < count; ++c) {
    children[c] = {boxDistance(nodes[node.firstChild + c].bounds, q), node.firstChild + c};
  }
  std::sort(children.begin(), children.begin() + count);
  for (std::uint32_t c = 0; c < count; ++c) {
    if (!(children[c].first < result.bound())) break;
    searchNode(nodes, order, positions, children[c].second, q, result);
  }
}

}  // namespace

std::size_t Octree::knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                        float* squaredDistances) const {
  return knnWithin(query, k, detail::kInfinity, ids, squaredDistances);
}

std::size_t Octree::knnWithin(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                              float* squaredDistances) const {
  k = std::min(k, pointCount());
  if (k == 0) return 0;
  const float q[3] = {query.x(), query.y(), query.z()};
  detail::NearestK nearest(k, ids, squaredDistances, squaredBound);
  if (boxDistance(root().bounds, q) < nearest.bound()) searchNode(nodes(), order(), m_cloud->positions, 0, q, nearest);
  return nearest.sort();
}

void Octree::radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
                    bool sortByDistance) const {
  out.clear();
  if (!(radiusM >= 0) || pointCount() == 0) return;
  thread_local std::vector<detail::WithinBound::Found> found;
  found.clear();
  // Points strictly below the bound are kept, so the next float up makes the promised "<=".
  detail::WithinBound within(std::nextafter(radiusM * radiusM, detail::kInfinity), found);
  const float q[3] = {query.x(), query.y(), query.z()};
  if (boxDistance(root().bounds, q) < within.bound()) searchNode(nodes(), order(), m_cloud->positions, 0, q, within);
  out.resize(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) out[i] = {found[i].rank, found[i].squaredDistance};
  if (sortByDistance) {
    std::sort(out.begin(), out.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
  }
}

}  // namespace pcan::spatial
