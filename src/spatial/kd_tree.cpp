// KdTree's single queries (kd_tree_search.h does the walking).
#include "spatial/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "spatial/kd_tree_search.h"

namespace pcan::spatial {

KdTree::KdTree(const core::PointCloud& cloud, int leafSize) : m_impl(std::make_unique<Impl>()) {
  m_impl->cloudPoints = cloud.pointCount();
  m_impl->layout = detail::buildTreeLayout(cloud, static_cast<std::size_t>(std::max(1, leafSize)));
}
KdTree::~KdTree() = default;

std::size_t KdTree::pointCount() const {
  return m_impl->cloudPoints;
}

std::size_t KdTree::indexedCount() const {
  return m_impl->layout.points.size();
}

std::vector<std::uint32_t> KdTree::leafOrder() const {
  return leafOrder(0, indexedCount());
}

std::vector<std::uint32_t> KdTree::leafOrder(std::size_t beginRank, std::size_t endRank) const {
  endRank = std::min(endRank, indexedCount());
  std::vector<std::uint32_t> ids(endRank > beginRank ? endRank - beginRank : 0);
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = m_impl->layout.points[beginRank + i].id;
  return ids;
}

std::size_t KdTree::knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                        float* squaredDistances) const {
  return knnWithin(query, k, detail::kInfinity, ids, squaredDistances);
}

std::size_t KdTree::knnWithin(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                              float* squaredDistances) const {
  k = std::min(k, indexedCount());
  if (k == 0) return 0;
  detail::NearestK nearest(k, ids, squaredDistances, squaredBound);
  detail::search(m_impl->layout, query, nearest);
  const std::size_t found = nearest.sort();
  for (std::size_t i = 0; i < found; ++i) ids[i] = m_impl->layout.points[ids[i]].id;  // ranks to ids
  return found;
}

void KdTree::radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
                    bool sortByDistance) const {
  out.clear();
  if (!(radiusM >= 0)) return;
  // Points strictly below the bound are kept, so the next float up makes the promised "<=".
  thread_local std::vector<detail::WithinBound::Found> found;
  found.clear();
  detail::WithinBound within(std::nextafter(radiusM * radiusM, detail::kInfinity), found);
  detail::search(m_impl->layout, query, within);
  out.resize(found.size());
  for (std::size_t i = 0; i < found.size(); ++i)
    out[i] = {m_impl->layout.points[found[i].rank].id, found[i].squaredDistance};
  if (sortByDistance) {
    std::sort(out.begin(), out.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
  }
}

}  // namespace pcan::spatial
