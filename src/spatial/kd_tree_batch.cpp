// KdTree::knnOfIndexed: the k nearest (or the floor's ball) of many points at once, one leaf of
// queries at a time.
//
// For a leaf's queries, every point within `reach` of the leaf's bounding box is gathered once
// (one tree walk); each query then takes its k nearest among them, keeping only those within
// reach. A query that finds k is exact: any point left out lies more than reach from the box, so
// more than reach from the query. One that finds fewer falls back to a full search. The reach is
// the largest k-th distance of the previous leaf plus a margin: in leaf order neighbouring leaves
// have similar density, so fallbacks are rare and the gathered set stays a few times k. On the
// 1 M room scan (16 nearest, leaves of 16): about 105 points gathered a leaf, 2 % fallbacks, half
// the time of one knn() a point. With a floor the gathering reaches at least the floor, so each
// query's ball is among the gathered points too.
#include <algorithm>
#include <cmath>

#include "spatial/kd_tree_search.h"

namespace pcan::spatial {

namespace {

// Beyond this many gathered points (48 k, at least 2048) a leaf is answered query by query: the
// reach was too large, say after a lone outlier.
constexpr std::size_t kMaxGatheredPerNeighbour = 48;
constexpr std::size_t kMaxGatheredAtLeast = 2048;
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

// d[j] = squared distance from q to gathered point j. The query is copied and the pointers are
// restrict so that the compiler vectorises the loop (with q read through a reference it did not).
void squaredDistances(const Gathered& g, const detail::TreePoint& q, std::vector<float>& out) {
  const std::size_t m = g.rank.size();
  out.resize(std::max(out.size(), m));
  const float qx = q.x, qy = q.y, qz = q.z;
  const float* __restrict x = g.x.data();
  const float* __restrict y = g.y.data();
  const float* __restrict z = g.z.data();
  float* __restrict d = out.data();
  for (std::size_t j = 0; j < m; ++j) {
    const float dx = x[j] - qx, dy = y[j] - qy, dz = z[j] - qz;
    d[j] = dx * dx + dy * dy + dz * dz;
  }
}

}  // namespace

void KdTree::knnOfIndexed(std::size_t beginRank, std::size_t endRank, std::size_t k, float minimumRadiusM,
                          std::size_t ballLimit, const KnnVisitor& visit) const {
  const detail::TreeLayout& t = m_impl->layout;
  endRank = std::min(endRank, t.points.size());
  k = std::min(k, t.points.size());
  if (beginRank >= endRank || k == 0) return;

  std::vector<std::uint32_t> leaves;
  Gathered near, sparse;
  std::size_t stride = 1;  // of the sparse subset, from the previous leaf's mean ball
  std::vector<float> d;
  std::vector<std::uint32_t> heapRanks(k);
  std::vector<float> heapDistances(k);
  std::vector<Neighbour> neighbours;
  std::vector<core::Vec3f> positions;
  std::vector<detail::WithinBound::Found> ball;
  const float floorSquared = minimumRadiusM > 0 ? minimumRadiusM * minimumRadiusM : -1.0f;
  float reach = -1;  // none yet

  auto emit = [&](std::uint32_t r) { visit(t.points[r].id, neighbours, positions); };
  auto add = [&](std::uint32_t rank, float squaredDistance) {
    const detail::TreePoint& p = t.points[rank];
    neighbours.push_back({p.id, squaredDistance});
    positions.push_back({p.x, p.y, p.z});
  };
  // Query `r` by a full search: the k nearest, or the ball if they lie within the floor.
  auto searchAlone = [&](std::uint32_t r) {
    const detail::TreePoint& p = t.points[r];
    const Eigen::Vector3f q(p.x, p.y, p.z);
    detail::NearestK heap(k, heapRanks.data(), heapDistances.data(), detail::kInfinity);
    detail::search(t, q, heap);
    neighbours.clear();
    positions.clear();
    const float kth = heapDistances[0];  // the heap's root
    if (heap.size() == k && kth <= floorSquared) {
      ball.clear();
      detail::WithinBound within(std::nextafter(floorSquared, detail::kInfinity), ball);
      detail::search(t, q, within);
      for (const auto& b : ball) add(b.rank, b.squaredDistance);
    } else {
      for (std::size_t j = 0; j < heap.size(); ++j) add(heapRanks[j], heapDistances[j]);
    }
    emit(r);
    return kth;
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
    // Gathering within the floor too makes every query's ball part of the gathered points.
    const float gather = std::max(reach, minimumRadiusM);
    for (unsigned a = 0; a < 3; ++a) {
      lo[a] -= gather;
      hi[a] += gather;
    }
    leaves.clear();
    detail::collectLeaves(t, 0, lo, hi, leaves);
    // The queries' own leaf first: its points make each query's bound tight soonest.
    near.clear();
    for (std::uint32_t r = node.first; r < node.first + node.count(); ++r) near.add(t.points[r], r);
    for (std::uint32_t l : leaves) {
      if (l == *leaf) continue;
      const detail::TreeNode& n = t.nodes[l];
      for (std::uint32_t r = n.first; r < n.first + n.count(); ++r) near.add(t.points[r], r);
    }

    float widest = 0;
    std::size_t ballPoints = 0, balls = 0;  // for the next leaf's stride
    auto nextStride = [&] {
      return balls > 0 && ballLimit > 0 ? std::max<std::size_t>(1, ballPoints / balls / ballLimit) : 1;
    };
    const std::size_t m = near.rank.size();
    if (m / stride > std::max(kMaxGatheredPerNeighbour * k, kMaxGatheredAtLeast)) {
      for (std::uint32_t r = qb; r < qe; ++r) {
        widest = std::max(widest, searchAlone(r));
        if (neighbours.size() > k) {  // a ball
          ballPoints += neighbours.size();
          ++balls;
        }
      }
      reach = std::sqrt(widest) * kReachMargin;
      stride = nextStride();
      continue;
    }
    // Where the balls are much larger than ballLimit, every stride-th gathered point stands in for
    // them: a query whose ball among these already holds k points surely has its k nearest within
    // the floor, so that subset is its answer. Other queries take the exact path below.
    if (stride > 1) {
      sparse.clear();
      for (std::size_t j = 0; j < m; j += stride) sparse.add(t.points[near.rank[j]], near.rank[j]);
    }
    const float limit = std::nextafter(gather * gather, detail::kInfinity);
    for (std::uint32_t r = qb; r < qe; ++r) {
      const detail::TreePoint& q = t.points[r];
      if (stride > 1) {
        const std::size_t ms = sparse.rank.size();
        squaredDistances(sparse, q, d);
        neighbours.clear();
        positions.clear();
        for (std::size_t j = 0; j < ms; ++j) {
          if (d[j] <= floorSquared) add(sparse.rank[j], d[j]);
        }
        if (neighbours.size() >= k) {
          emit(r);
          ballPoints += neighbours.size() * stride;
          ++balls;
          continue;
        }
      }
      squaredDistances(near, q, d);
      detail::NearestK heap(k, heapRanks.data(), heapDistances.data(), limit);
      for (std::size_t j = 0; j < m; ++j) {
        if (d[j] < heap.bound()) heap.add(d[j], static_cast<std::uint32_t>(j));
      }
      if (heap.size() == k) {
        const float kth = heapDistances[0];
        neighbours.clear();
        positions.clear();
        if (kth <= floorSquared) {
          for (std::size_t j = 0; j < m; ++j) {
            if (d[j] <= floorSquared) add(near.rank[j], d[j]);
          }
          ballPoints += neighbours.size();
          ++balls;
        } else {
          for (std::size_t j = 0; j < k; ++j) add(near.rank[heapRanks[j]], heapDistances[j]);
        }
        emit(r);
        widest = std::max(widest, kth);
      } else {
        widest = std::max(widest, searchAlone(r));
      }
    }
    stride = nextStride();
    reach = std::sqrt(widest) * kReachMargin;
  }
}

}  // namespace pcan::spatial
