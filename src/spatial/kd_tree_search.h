#pragma once
// KdTree's searches over its layout (internal to the spatial module): depth-first, nearer child
// first, the far child only when the query's distance to it (the sum of the per-axis gaps, kept
// incrementally as in Arya & Mount's search) can still beat the result's bound. Results hold ranks
// (indices into layout.points), which the callers turn into cloud ids.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "spatial/kd_tree_layout.h"

namespace pcan::spatial::detail {

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The k nearest so far as a max-heap on distance: the root is the k-th nearest, the bound. Before
// the heap is full the bound is the one given (infinity: none).
class NearestK {
 public:
  NearestK(std::size_t k, std::uint32_t* ranks, float* distances, float bound)
      : m_k(k), m_ranks(ranks), m_d(distances), m_bound(bound) {}
  [[nodiscard]] float bound() const { return m_bound; }
  [[nodiscard]] std::size_t size() const { return m_size; }
  void add(float d, std::uint32_t rank) {  // only called with d < bound()
    if (m_size < m_k) {
      std::size_t i = m_size++;
      while (i > 0 && m_d[(i - 1) / 2] < d) {
        m_d[i] = m_d[(i - 1) / 2];
        m_ranks[i] = m_ranks[(i - 1) / 2];
        i = (i - 1) / 2;
      }
      m_d[i] = d;
      m_ranks[i] = rank;
      if (m_size == m_k) m_bound = m_d[0];
      return;
    }
    siftDown(0, m_k, d, rank);
    m_bound = m_d[0];
  }
  // Sorts the heap in place, nearest first; returns the count.
  std::size_t sort() {
    for (std::size_t end = m_size; end > 1; --end) {
      const float d = m_d[end - 1];
      const std::uint32_t rank = m_ranks[end - 1];
      m_d[end - 1] = m_d[0];
      m_ranks[end - 1] = m_ranks[0];
      siftDown(0, end - 1, d, rank);
    }
    return m_size;
  }

 private:
  // Places (d, rank) at `i` of the heap [0, size), moving larger children up.
  void siftDown(std::size_t i, std::size_t size, float d, std::uint32_t rank) {
    for (;;) {
      std::size_t c = 2 * i + 1;
      if (c >= size) break;
      if (c + 1 < size && m_d[c + 1] > m_d[c]) ++c;
      if (!(m_d[c] > d)) break;
      m_d[i] = m_d[c];
      m_ranks[i] = m_ranks[c];
      i = c;
    }
    m_d[i] = d;
    m_ranks[i] = rank;
  }

  std::size_t m_k, m_size = 0;
  std::uint32_t* m_ranks;
  float* m_d;
  float m_bound;
};

// The k nearest so far in no order: a point below the bound takes the farthest one's place, and the
// farthest is found again by a scan of the k (no branch to mispredict): cheaper than a heap's
// sift for the k of a growth (16).
template <std::size_t K = 0>
class NearestKAnyOrder {
 public:
  NearestKAnyOrder(std::size_t k, std::uint32_t* ids, float* distances, float bound)
      : m_k(K > 0 ? K : k), m_ids(ids), m_d(distances), m_bound(bound) {}
  [[nodiscard]] float bound() const { return m_bound; }
  [[nodiscard]] std::size_t size() const { return m_size; }
  void add(float d, std::uint32_t id) {  // only called with d < bound()
    if (m_size < m_k) {
      m_d[m_size] = d;
      m_ids[m_size] = id;
      if (++m_size == m_k) findFarthest();
      return;
    }
    m_d[m_farthest] = d;
    m_ids[m_farthest] = id;
    findFarthest();
  }

 private:
  void findFarthest() {
    float farthest = m_d[0];
    std::size_t at = 0;
    const std::size_t k = K > 0 ? K : m_k;
    for (std::size_t i = 1; i < k; ++i) {
      const bool beyond = m_d[i] > farthest;
      farthest = beyond ? m_d[i] : farthest;
      at = beyond ? i : at;
    }
    m_farthest = at;
    m_bound = farthest;
  }

  std::size_t m_k, m_size = 0, m_farthest = 0;
  std::uint32_t* m_ids;
  float* m_d;
  float m_bound;
};

// Every point closer than a fixed bound.
class WithinBound {
 public:
  struct Found {
    std::uint32_t rank;
    float squaredDistance;
  };
  WithinBound(float bound, std::vector<Found>& out) : m_bound(bound), m_out(out) {}
  [[nodiscard]] float bound() const { return m_bound; }
  void add(float d, std::uint32_t rank) { m_out.push_back({rank, d}); }

 private:
  float m_bound;
  std::vector<Found>& m_out;
};

template <typename Result>
void searchNode(const TreeLayout& t, std::uint32_t at, const float q[3], float gaps[3], Result& result) {
  const TreeNode& node = t.nodes[at];
  if (node.isLeaf()) {
    const std::uint32_t end = node.first + node.count();
    for (std::uint32_t r = node.first; r != end; ++r) {
      const TreePoint& p = t.points[r];
      const float dx = p.x - q[0], dy = p.y - q[1], dz = p.z - q[2];
      const float d = dx * dx + dy * dy + dz * dz;
      if (d < result.bound()) result.add(d, r);
    }
    return;
  }
  const unsigned dim = node.dim();
  const float toLow = q[dim] - node.low, toHigh = q[dim] - node.high;
  const bool leftFirst = toLow + toHigh < 0;  // nearer the left child's side of the gap
  const std::uint32_t nearer = leftFirst ? node.first : node.first + 1;
  const std::uint32_t farther = leftFirst ? node.first + 1 : node.first;
  const float gapToFarther = leftFirst ? toHigh * toHigh : toLow * toLow;
  searchNode(t, nearer, q, gaps, result);
  const float saved = gaps[dim];
  gaps[dim] = std::max(saved, gapToFarther);
  // Each gap is at most the matching term of any farther point's distance, and float rounding is
  // monotone, so this sum never exceeds that distance: no point is wrongly skipped.
  if ((gaps[0] + gaps[1]) + gaps[2] < result.bound()) searchNode(t, farther, q, gaps, result);
  gaps[dim] = saved;
}

template <typename Result>
void search(const TreeLayout& t, const Eigen::Vector3f& query, Result& result) {
  if (t.nodes.empty()) return;
  const float q[3] = {query.x(), query.y(), query.z()};
  float gaps[3];
  for (int d = 0; d < 3; ++d) {
    const float below = t.boundsMin[d] - q[d], above = q[d] - t.boundsMax[d];
    gaps[d] = below > 0 ? below * below : (above > 0 ? above * above : 0.0f);
  }
  if ((gaps[0] + gaps[1]) + gaps[2] < result.bound()) searchNode(t, 0, q, gaps, result);
}

// Appends the leaves (node indices) under `at` that may hold points inside the box [lo, hi]: a
// superset, from the split planes alone.
inline void collectLeaves(const TreeLayout& t, std::uint32_t at, const float lo[3], const float hi[3],
                          std::vector<std::uint32_t>& out) {
  const TreeNode& node = t.nodes[at];
  if (node.isLeaf()) {
    out.push_back(at);
    return;
  }
  const unsigned dim = node.dim();
  if (lo[dim] <= node.low) collectLeaves(t, node.first, lo, hi, out);
  if (hi[dim] >= node.high) collectLeaves(t, node.first + 1, lo, hi, out);
}

}  // namespace pcan::spatial::detail
