#include "spatial/neighbour_graph.h"

#include <algorithm>

#include "spatial/parallel_blocks.h"

namespace pcan::spatial {

NeighbourGraph::NeighbourGraph(const KdTree& tree, std::size_t k, core::ProgressSink* progress)
    : m_k(std::clamp<std::size_t>(k, 1, 255)) {
  const std::size_t n = tree.pointCount();
  m_ids.resize(n * m_k);
  m_count.resize(n);
  std::fill(m_count.begin(), m_count.end(), std::uint8_t{0});  // points the tree left out keep none
  const bool done = forEachBlock(
      tree.indexedCount(), 4096, progress, "neighbour graph", 0.0, 1.0, [&](std::size_t begin, std::size_t end) {
        tree.knnOfIndexed(begin, end, m_k, 0.0f, 0,
                          [&](std::uint32_t id, std::span<const Neighbour> near, std::span<const core::Vec3f>) {
                            std::uint32_t* out = m_ids.data() + std::size_t{id} * m_k;
                            for (std::size_t j = 0; j < near.size(); ++j) out[j] = near[j].id;
                            m_count[id] = static_cast<std::uint8_t>(near.size());
                          });
      });
  if (!done) {
    m_ids.clear();
    m_count.clear();
  }
}

}  // namespace pcan::spatial
