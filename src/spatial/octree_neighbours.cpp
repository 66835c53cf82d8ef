// Octree's neighbour queries: depth first, the children nearest the query first, a child only
// when its tight box is nearer than the k-th nearest found so far (the box distance never exceeds
// the distance of a point inside it: float subtraction, squaring and addition never reverse an
// order). The leaves' points are read where the cloud keeps them. Also the gathering of a box's
// points for knnAlong (octree_nearby.cpp), which starts and records its path as a search does.
#include <algorithm>
#include <array>
#include <bit>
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

// A search's path, recorded into `record` until the first leaf is reached (then null): each node
// entered is appended, and taken off again when no leaf was reached below it.
void enterPath(SearchHint*& record, std::uint32_t at, const Octree::Node& node) {
  if (record == nullptr) return;
  record->path[record->length++] = at;
  if (node.isLeaf()) record = nullptr;
}
void leavePath(SearchHint* record) {
  if (record != nullptr) --record->length;
}

template <typename Result>
void searchNode(std::span<const Octree::Node> nodes, std::span<const std::uint32_t> order,
                const core::Array<core::Vec3f>& positions, std::uint32_t at, const float q[3], Result& result,
                SearchHint*& record) {
  const Octree::Node& node = nodes[at];
  enterPath(record, at, node);
  if (node.isLeaf()) {
    for (std::uint32_t k = node.begin; k < node.end; ++k) __builtin_prefetch(&positions[order[k]]);
    // Those below the bound gathered without a branch (a third of a leaf's points pass, at random:
    // a mispredicted branch each), then added, each tested again against the bound as it tightens.
    constexpr std::uint32_t kChunk = 64;
    std::array<float, kChunk> distances;
    std::array<std::uint32_t, kChunk> ids;
    for (std::uint32_t first = node.begin; first < node.end; first += kChunk) {
      const std::uint32_t last = std::min(node.end, first + kChunk);
      const float bound = result.bound();
      std::uint32_t below = 0;
      for (std::uint32_t k = first; k < last; ++k) {
        const core::Vec3f& p = positions[order[k]];
        const float dx = p.x - q[0], dy = p.y - q[1], dz = p.z - q[2];
        distances[below] = dx * dx + dy * dy + dz * dz;
        ids[below] = order[k];
        below += distances[below] < bound ? 1 : 0;
      }
      for (std::uint32_t i = 0; i < below; ++i) {
        if (distances[i] < result.bound()) result.add(distances[i], ids[i]);
      }
    }
    return;
  }
  // The children nearest first, by insertion (at most 8; those beyond the bound are left out).
  std::array<std::pair<float, std::uint32_t>, 8> children;
  std::uint32_t count = 0;
  for (std::uint32_t c = node.firstChild; c < node.firstChild + node.childCount; ++c) {
    const float d = boxDistance(nodes[c].bounds, q);
    if (!(d < result.bound())) continue;
    std::uint32_t i = count++;
    for (; i > 0 && children[i - 1].first > d; --i) children[i] = children[i - 1];
    children[i] = {d, c};
  }
  for (std::uint32_t c = 0; c < count; ++c) {
    if (!(children[c].first < result.bound())) break;
    searchNode(nodes, order, positions, children[c].second, q, result, record);
  }
  leavePath(record);
}

template <typename Result>
void search(std::span<const Octree::Node> nodes, std::span<const std::uint32_t> order,
            const core::Array<core::Vec3f>& positions, std::uint32_t start, const float q[3], Result& result,
            SearchHint* record = nullptr) {
  if (boxDistance(nodes[start].bounds, q) < result.bound()) {
    searchNode(nodes, order, positions, start, q, result, record);
  }
}

// The points of a box into the walk's candidates (Octree::gather, for knnAlong).
struct Gathering {
  std::span<const Octree::Node> nodes;
  std::span<const std::uint32_t> order;
  const core::Array<core::Vec3f>& positions;
  const Aabb& box;
  NearbyWalk& walk;
  SearchHint* record;  // enterPath's
  std::size_t count = 0;
};

void gatherNode(std::uint32_t at, Gathering& g) {
  const Octree::Node& node = g.nodes[at];
  if (!node.bounds.meets(g.box)) return;
  enterPath(g.record, at, node);
  if (!node.isLeaf()) {
    for (std::uint32_t c = node.firstChild; c < node.firstChild + node.childCount; ++c) gatherNode(c, g);
    leavePath(g.record);
    return;
  }
  NearbyWalk& w = g.walk;
  if (g.count + node.pointCount() > w.candidates.size()) {
    const std::size_t size = std::max(2 * w.candidates.size(), g.count + node.pointCount() + 1024);
    for (std::vector<float>* v : {&w.x, &w.y, &w.z, &w.candidateDistances}) v->resize(size);
    w.candidates.resize(size);
    w.below.resize(size);
  }
  for (std::uint32_t k = node.begin; k < node.end; ++k) __builtin_prefetch(&g.positions[g.order[k]]);
  const Eigen::Vector3f& lo = g.box.min;
  const Eigen::Vector3f& hi = g.box.max;
  std::size_t m = g.count;
  for (std::uint32_t k = node.begin; k < node.end; ++k) {  // written always, kept when inside
    const std::uint32_t id = g.order[k];
    const core::Vec3f& p = g.positions[id];
    w.x[m] = p.x;
    w.y[m] = p.y;
    w.z[m] = p.z;
    w.candidates[m] = id;
    // Aabb::contains without its branches (it stops at the first axis outside: 8 % of a click).
    m += static_cast<std::size_t>((p.x >= lo.x()) & (p.x <= hi.x()) & (p.y >= lo.y()) & (p.y <= hi.y()) &
                                  (p.z >= lo.z()) & (p.z <= hi.z()));
  }
  g.count = m;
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
  search(nodes(), order(), m_cloud->positions, 0, q, nearest);
  return nearest.sort();
}

std::size_t Octree::startOf(const SearchHint& hint, const float q[3], float radius) const {
  if (!(m_cellsPerMetre > 0) || hint.length < 2 || hint.length > hint.path.size()) return 0;
  if (!(radius >= 0 && radius < detail::kInfinity)) return 0;  // no bound, or NaN: the root
  if (!(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2]))) return 0;
  // A code's cell coordinate is within a quarter of the finest cell of the exact one (two float
  // roundings of an offset below the cube's side): the ball grown by two finest cells, if both its
  // ends fall in one cell at a depth, lies in that cell with every point of it coded there.
  const float reach = radius + 2.0f / m_cellsPerMetre;
  std::array<std::uint32_t, 3> low;
  std::uint32_t spread = 0;
  for (int a = 0; a < 3; ++a) {
    low[a] = detail::cellCoordinate(q[a] - reach - m_cubeMin[a], m_cellsPerMetre);
    spread |= low[a] ^ detail::cellCoordinate(q[a] + reach - m_cubeMin[a], m_cellsPerMetre);
  }
  const auto fits = static_cast<std::size_t>(kMaxDepth - std::bit_width(spread));  // no deeper cell holds it
  // The path holds a node of each depth from the root's 0; the deepest of them in the ball's cell.
  for (std::size_t depth = std::min<std::size_t>(hint.length - 1, fits); depth > 0; --depth) {
    if (hint.path[depth] >= m_nodes.size()) return 0;
    const Node& node = m_nodes[hint.path[depth]];
    const int shift = kMaxDepth - static_cast<int>(depth);
    bool same = true;
    for (int a = 0; a < 3 && same; ++a) {
      // Every point of the node is in the node's cell, and its bounds' ends are two of them; when
      // they disagree, a non-finite point (coded 0 or last) spoilt the box: no start there.
      const float lo = node.bounds.min[a], hi = node.bounds.max[a];
      const std::uint32_t cell = detail::cellCoordinate(lo - m_cubeMin[a], m_cellsPerMetre) >> shift;
      same = std::isfinite(lo) && std::isfinite(hi) && cell == low[a] >> shift &&
             detail::cellCoordinate(hi - m_cubeMin[a], m_cellsPerMetre) >> shift == cell;
    }
    if (same) return depth;
  }
  return 0;
}

std::uint32_t Octree::startFrom(SearchHint& hint, const float centre[3], float radius) const {
  const std::size_t depth = startOf(hint, centre, radius);
  hint.length = static_cast<std::uint8_t>(depth);  // the path down to the start is kept
  return depth > 0 ? hint.path[depth] : 0;
}

std::size_t Octree::gather(const Aabb& box, NearbyWalk& walk) const {
  const Eigen::Vector3f centre = (box.min + box.max) / 2;
  const float c[3] = {centre.x(), centre.y(), centre.z()};
  const std::uint32_t start = startFrom(walk.hint, c, (box.max - centre).norm());
  Gathering g{nodes(), order(), m_cloud->positions, box, walk, &walk.hint};
  gatherNode(start, g);
  return g.count;
}

std::size_t Octree::knnNear(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                            float* squaredDistances, SearchHint& hint) const {
  k = std::min(k, pointCount());
  if (k == 0) return 0;
  const float q[3] = {query.x(), query.y(), query.z()};
  // From the deepest node of the last path whose cell holds the ball; the search records its own
  // path from there.
  const std::uint32_t start = startFrom(hint, q, std::sqrt(squaredBound));
  if (k == 16) {  // the growths' k, unrolled
    detail::NearestKAnyOrder<16> nearest(k, ids, squaredDistances, squaredBound);
    search(nodes(), order(), m_cloud->positions, start, q, nearest, &hint);
    return nearest.size();
  }
  detail::NearestKAnyOrder<> nearest(k, ids, squaredDistances, squaredBound);
  search(nodes(), order(), m_cloud->positions, start, q, nearest, &hint);
  return nearest.size();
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
  search(nodes(), order(), m_cloud->positions, 0, q, within);
  out.resize(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) out[i] = {found[i].rank, found[i].squaredDistance};
  if (sortByDistance) {
    std::sort(out.begin(), out.end(),
              [](const Neighbour& a, const Neighbour& b) { return a.squaredDistanceM2 < b.squaredDistanceM2; });
  }
}

}  // namespace pcan::spatial
