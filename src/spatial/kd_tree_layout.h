#pragma once
// The memory layout of KdTree (internal to the spatial module): kd_tree_build.cpp writes it,
// kd_tree.cpp searches it.
//
// The tree keeps its own copy of the positions in leaf order, each with its cloud index, so a leaf
// is one contiguous run of 16-byte records (four to a cache line) and a search reads no memory of
// the cloud. Nodes are stored with both children side by side (right = left + 1), root first.

#include <cstdint>
#include <vector>

#include "core/array.h"
#include "core/point_cloud.h"
#include "spatial/kd_tree.h"

namespace pcan::spatial::detail {

struct TreePoint {
  float x, y, z;
  std::uint32_t id;  // index into the cloud
  [[nodiscard]] float operator[](unsigned dim) const { return dim == 0 ? x : (dim == 1 ? y : z); }
};

struct TreeNode {
  static constexpr std::uint32_t kLeaf = 3;
  // Inner node: every left point has coordinate <= low on `dim`, every right point >= high (low
  // is the left child's largest coordinate, high the right child's smallest), so a query's
  // distance to the far side is |q - high| or |q - low|: the gap between the children counts.
  float low = 0, high = 0;
  std::uint32_t first = 0;       // inner: index of the left child; leaf: first point
  std::uint32_t dimOrCount = 0;  // inner: dim (0..2); leaf: kLeaf | (point count << 2)

  [[nodiscard]] bool isLeaf() const { return (dimOrCount & 3u) == kLeaf; }
  [[nodiscard]] unsigned dim() const { return dimOrCount & 3u; }
  [[nodiscard]] std::uint32_t count() const { return dimOrCount >> 2; }
};

struct TreeLayout {
  core::Array<TreePoint> points;      // the finite points of the cloud, in leaf order
  std::vector<TreeNode> nodes;        // empty when no point is finite
  std::vector<std::uint32_t> leaves;  // node indices of the leaves, in the order of their points
  float boundsMin[3] = {0, 0, 0}, boundsMax[3] = {0, 0, 0};
};

// Builds over the finite points of `cloud` with at most leafSize points a leaf, the two halves of
// every big node in parallel. The layout depends only on the points, not on the thread count.
[[nodiscard]] TreeLayout buildTreeLayout(const core::PointCloud& cloud, std::size_t leafSize);

}  // namespace pcan::spatial::detail

namespace pcan::spatial {
struct KdTree::Impl {
  std::size_t cloudPoints = 0;
  detail::TreeLayout layout;
};
}  // namespace pcan::spatial
