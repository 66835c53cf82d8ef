#include "spatial/normal_orientation.h"

#include <tbb/parallel_sort.h>

#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/array.h"
#include "spatial/parallel_blocks.h"

namespace pcan::spatial {

namespace {

constexpr int kBuckets = 128;

float dot(const core::Vec3f& a, const core::Vec3f& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// A monotone-enough priority queue for Prim's algorithm over bucketed weights: pushes may go below
// the current minimum, so the cursor moves back to them.
class BucketQueue {
 public:
  struct Entry {
    std::uint32_t node, parent;
  };
  void push(int bucket, Entry e) {
    m_buckets[static_cast<std::size_t>(bucket)].push_back(e);
    m_lowest = std::min(m_lowest, bucket);
    ++m_size;
  }
  bool pop(Entry& e) {
    if (m_size == 0) return false;
    while (m_buckets[static_cast<std::size_t>(m_lowest)].empty()) ++m_lowest;
    auto& b = m_buckets[static_cast<std::size_t>(m_lowest)];
    e = b.back();
    b.pop_back();
    --m_size;
    return true;
  }

 private:
  std::array<std::vector<Entry>, kBuckets> m_buckets;
  int m_lowest = kBuckets - 1;
  std::size_t m_size = 0;
};

int bucketOf(float alignment) {
  const float w = 1.0f - std::min(1.0f, std::abs(alignment));
  return std::min(kBuckets - 1, static_cast<int>(std::sqrt(w) * kBuckets));
}

}  // namespace

core::Result<PropagationReport> orientNormalsByPropagation(core::PointCloud& cloud, const KdTree& tree,
                                                           int neighbourCount, core::ProgressSink* progress) {
  const std::size_t n = cloud.pointCount();
  if (!cloud.hasNormals()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "orienting normals needs normals");
  }
  if (tree.pointCount() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the k-d tree was built over another cloud");
  }
  const auto k = static_cast<std::size_t>(std::clamp(neighbourCount, 1, 64));
  // The graph: each point's k nearest others (the first of k + 1 is the point itself).
  core::Array<std::uint32_t> graph(n * k);
  if (tree.indexedCount() < n) {  // points the tree left out (non-finite) link only to themselves
    for (std::size_t i = 0; i < n; ++i) std::fill_n(&graph[i * k], k, static_cast<std::uint32_t>(i));
  }
  const bool built = forEachBlock(
      tree.indexedCount(), 4096, progress, "orienting normals: neighbour graph", 0.0, 0.5,
      [&](std::size_t begin, std::size_t end) {
        tree.knnOfIndexed(begin, end, k + 1, 0.0f, 0,
                          [&](std::uint32_t i, std::span<const Neighbour> near, std::span<const core::Vec3f>) {
                            std::size_t out = 0;
                            for (std::size_t j = 0; j < near.size() && out < k; ++j) {
                              if (near[j].id != i) graph[std::size_t{i} * k + out++] = near[j].id;
                            }
                            for (; out < k; ++out) graph[std::size_t{i} * k + out] = i;
                          });
      });
  if (!built) return core::makeError(core::ErrorCode::Cancelled, "normal orientation cancelled");

  // Seeds in order of height: each unvisited point starts a new part at its lowest point.
  std::vector<std::uint32_t> byHeight(n);
  std::iota(byHeight.begin(), byHeight.end(), 0u);
  tbb::parallel_sort(byHeight.begin(), byHeight.end(), [&](std::uint32_t a, std::uint32_t b) {
    return cloud.positions[a].z < cloud.positions[b].z || (cloud.positions[a].z == cloud.positions[b].z && a < b);
  });

  core::Array<core::Vec3f> normals = cloud.normals;  // written back only when complete
  std::vector<std::uint8_t> visited(n, 0);
  PropagationReport report;
  BucketQueue queue;
  std::size_t done = 0;
  for (std::uint32_t seed : byHeight) {
    if (visited[seed]) continue;
    // The graph is directed (k nearest of each point): a point that is no one's neighbour is only
    // reached here, and joins the part of its best-aligned visited neighbour if it has one.
    std::uint32_t parent = seed;
    float bestAlignment = -1;
    for (std::size_t j = 0; j < k; ++j) {
      const std::uint32_t m = graph[std::size_t{seed} * k + j];
      const float a = std::abs(dot(normals[seed], normals[m]));
      if (visited[m] && a > bestAlignment) {
        bestAlignment = a;
        parent = m;
      }
    }
    if (parent == seed) {
      ++report.components;
      if (normals[seed].z < 0) {
        normals[seed] = {-normals[seed].x, -normals[seed].y, -normals[seed].z};
        ++report.flipped;
      }
    }
    queue.push(0, {seed, parent});
    BucketQueue::Entry e{};
    while (queue.pop(e)) {
      if (visited[e.node]) continue;
      visited[e.node] = 1;
      core::Vec3f& nv = normals[e.node];
      if (e.node != e.parent && dot(nv, normals[e.parent]) < 0) {
        nv = {-nv.x, -nv.y, -nv.z};
        ++report.flipped;
      }
      for (std::size_t j = 0; j < k; ++j) {
        const std::uint32_t m = graph[std::size_t{e.node} * k + j];
        if (!visited[m]) queue.push(bucketOf(dot(nv, normals[m])), {m, e.node});
      }
      if (++done % (1u << 20) == 0) {
        core::reportProgress(progress, 0.5 + 0.5 * static_cast<double>(done) / static_cast<double>(n),
                             "orienting normals: spanning tree");
        if (core::cancelRequested(progress)) {
          return core::makeError(core::ErrorCode::Cancelled, "normal orientation cancelled");
        }
      }
    }
  }
  cloud.normals = std::move(normals);
  return report;
}

}  // namespace pcan::spatial
