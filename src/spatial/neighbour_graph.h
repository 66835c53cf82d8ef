#pragma once
// NeighbourGraph: every point's k nearest (itself included, as KdTree::knn gives them), computed
// once with the batched kNN and kept, so that tools that walk a surface point by point (one-click
// object selection) follow edges instead of querying the tree: about 30 times fewer cycles a step.
// 4 k bytes a point (64 for k = 16: 320 MB at 5 M points), so it is built on demand, not on load.

#include <cstdint>
#include <span>

#include "core/array.h"
#include "core/progress.h"
#include "spatial/kd_tree.h"

namespace pcan::spatial {

class NeighbourGraph {
 public:
  // Both cores; progress and cancel through the sink (a cancelled build leaves an empty graph).
  NeighbourGraph(const KdTree& tree, std::size_t k, core::ProgressSink* progress = nullptr);

  [[nodiscard]] std::size_t k() const { return m_k; }
  [[nodiscard]] std::size_t pointCount() const { return m_count.size(); }
  [[nodiscard]] bool empty() const { return m_count.empty(); }
  // Point i's neighbours, in no particular order; fewer than k only in clouds of fewer points, and
  // none for points the tree left out (non-finite).
  [[nodiscard]] std::span<const std::uint32_t> neighbours(std::uint32_t i) const {
    return {m_ids.data() + std::size_t{i} * m_k, m_count[i]};
  }

 private:
  std::size_t m_k;
  core::Array<std::uint32_t> m_ids;   // pointCount * k
  core::Array<std::uint8_t> m_count;  // per point, at most k (k <= 255)
};

}  // namespace pcan::spatial
