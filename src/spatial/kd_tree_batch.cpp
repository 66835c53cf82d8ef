// KdTree::knnOfIndexed: the k nearest of many points at once, one leaf of queries at a time.
//
// For a leaf's queries, every point within `reach` of the leaf's bounding box is gathered once
// (one tree walk); each query then takes its k nearest among them, keeping only those within
// reach. A query that finds k is exact: any point left out lies more than reach from the box, so
// more than reach from the query. One that finds fewer falls back to a full search. The reach is
// the largest k-th distance of the previous leaf plus a margin: in leaf order neighbouring leaves
// have similar density, so fallbacks are rare and the gathered set stays a few times k. On the
// 1 M room scan (16 nearest, leaves of 16): about 105 points gathered a leaf, 2 % fallbacks, half
// the time of one knn() a point.
#include <algorithm>
#include <cmath>

#include "spatial/kd_tree_search.h"

namespace pcan::spatial {

namespace {

// Beyond this many gathered points a leaf is answered query by query (the reach was too large,
// say after a lone outlier).
constexpr std::size_t kMaxGatheredPerNeighbour = 48;
// Reach over the previous leaf's widest k-th distance. Measured on the 1 M room scan: 1.0 leaves
// 19 % of the queries to the fallback, 1.1 2 %, 1.5 0.2 % but gathers 40 % more.
constexpr float kReachMargin = 1.1f;

struct Gathered {
  std::vector<float> x, y, z;
  std::vector<std::uint32_t> rank;
  void clear() {
    x.clear();
    y.clear();
    z.clear();
    rank.clear();
  }
  void add(const detail::TreePoint& p, std::uint32_t r) {
    x.push_back(p.x);
    y.push_back(p.y);
    z.push_back(p.z);
    rank.push_back(r);
  }
};

}  // namespace

void KdTree::knnOfIndexed(std::size_t beginRank, std::size_t endRank, std::size_t k, const KnnVisitor& visit) const {
  const detail::TreeLayout& t = m_impl->layout;
  endRank = std::min(endRank, t.points.size());
  k = std::min(k, t.points.size());
  if (beginRank >= endRank || k == 0) return;

  std::vector<std::uint32_t> leaves;
  Gathered near;
  std::vector<float> d;
  std::vector<std::uint32_t> heapRanks(k);
  std::vector<float> heapDistances(k);
  std::vector<Neighbour> neighbours(k);
  std::vector<core::Vec3f> positions(k);
  float reach = -1;  // none yet

  // Answers query `r` from the heap, whose entries are gathered indices (or ranks, if `direct`).
  auto answer = [&](std::uint32_t r, std::size_t found, bool direct) {
    for (std::size_t j = 0; j < found; ++j) {
      const std::uint32_t rank = direct ? heapRanks[j] : near.rank[heapRanks[j]];
      const detail::TreePoint& p = t.points[rank];
      neighbours[j] = {p.id, heapDistances[j]};
      positions[j] = {p.x, p.y, p.z};
    }
    visit(t.points[r].id, std::span(neighbours.data(), found), std::span(positions.data(), found));
  };
  auto searchAlone = [&](std::uint32_t r) {
    const detail::TreePoint& p = t.points[r];
    detail::NearestK heap(k, heapRanks.data(), heapDistances.data(), detail::kInfinity);
    detail::search(t, Eigen::Vector3f(p.x, p.y, p.z), heap);
    answer(r, heap.size(), true);
    return heapDistances[0];  // the k-th (heap root)
  };

  // The leaf holding beginRank: the last whose first point is at or before it.
  auto leaf = std::upper_bound(t.leaves.begin(), t.leaves.end(), beginRank,
                               [&](std::size_t rank, std::uint32_t node) { return rank < t.nodes[node].first; });
  --leaf;
  for (; leaf != t.leaves.end() && t.nodes[*leaf].first < endRank; ++leaf) {
    const detail::TreeNode& node = t.nodes[*leaf];
    std::uint32_t qb = std::max<std::uint32_t>(node.first, static_cast<std::uint32_t>(beginRank));
    const std::uint32_t qe = std::min<std::uint32_t>(node.first + node.count(), static_cast<std::uint32_t>(endRank));
    if (reach < 0) reach = std::sqrt(searchAlone(qb++));  // first query of the call
    if (qb >= qe) continue;

    float lo[3], hi[3];
    for (unsigned a = 0; a < 3; ++a) lo[a] = hi[a] = t.points[qb][a];
    for (std::uint32_t r = qb + 1; r < qe; ++r) {
      for (unsigned a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], t.points[r][a]);
        hi[a] = std::max(hi[a], t.points[r][a]);
      }
    }
    for (unsigned a = 0; a < 3; ++a) {
      lo[a] -= reach;
      hi[a] += reach;
    }
    leaves.clear();
    detail::collectLeaves(t, 0, lo, hi, leaves);
    near.clear();
    for (std::uint32_t l : leaves) {
      const detail::TreeNode& n = t.nodes[l];
      for (std::uint32_t r = n.first; r < n.first + n.count(); ++r) near.add(t.points[r], r);
    }

    float widest = 0;
    if (near.rank.size() > kMaxGatheredPerNeighbour * k) {
      for (std::uint32_t r = qb; r < qe; ++r) widest = std::max(widest, searchAlone(r));
      reach = std::sqrt(widest) * kReachMargin;
      continue;
    }
    const std::size_t m = near.rank.size();
    d.resize(m);
    const float limit = std::nextafter(reach * reach, detail::kInfinity);
    for (std::uint32_t r = qb; r < qe; ++r) {
      const detail::TreePoint& q = t.points[r];
      for (std::size_t j = 0; j < m; ++j) {  // vectorised: no branch
        const float dx = near.x[j] - q.x, dy = near.y[j] - q.y, dz = near.z[j] - q.z;
        d[j] = dx * dx + dy * dy + dz * dz;
      }
      detail::NearestK heap(k, heapRanks.data(), heapDistances.data(), limit);
      for (std::size_t j = 0; j < m; ++j) {
        if (d[j] < heap.bound()) heap.add(d[j], static_cast<std::uint32_t>(j));
      }
      if (heap.size() == k) {
        answer(r, k, false);
        widest = std::max(widest, heapDistances[0]);
      } else {
        widest = std::max(widest, searchAlone(r));
      }
    }
    reach = std::sqrt(widest) * kReachMargin;
  }
}

}  // namespace pcan::spatial
