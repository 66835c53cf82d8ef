// Builds KdTree's layout (kd_tree_layout.h): split every node at the middle of its tight bounding
// box along the longest side (in half by count where all its points coincide), partitioning the
// tree's own copy of the points in place, until at most leafSize points remain.
//
// Why not nanoflann (issue 3): Debian 12 ships nanoflann 1.4.3, whose build is single-threaded and
// which reads every coordinate through the cloud (a cache miss per point per level on unordered
// files). Here each level is one sequential pass over 16-byte records, and the two halves of every
// node above kParallelPoints are built as parallel tasks.
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "spatial/kd_tree_layout.h"

namespace pcan::spatial::detail {

namespace {

constexpr std::size_t kParallelPoints = 32768;  // below this a subtree is one serial task
constexpr std::size_t kFillBlock = 65536;

struct Box {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
  void add(const TreePoint& p) {
    for (unsigned d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  }
  void add(const Box& b) {
    for (unsigned d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], b.lo[d]);
      hi[d] = std::max(hi[d], b.hi[d]);
    }
  }
};

struct Split {
  std::size_t middle;  // first point of the right half
  unsigned dim;
  Box left, right;
};

Split split(TreePoint* points, std::size_t begin, std::size_t end, const Box& box) {
  Split s{};
  s.dim = 0;
  for (unsigned d = 1; d < 3; ++d) {
    if (box.hi[d] - box.lo[d] > box.hi[s.dim] - box.lo[s.dim]) s.dim = d;
  }
  const unsigned dim = s.dim;
  if (!(box.hi[dim] > box.lo[dim])) {  // every point the same: halve by count
    s.middle = begin + (end - begin) / 2;
    s.left = s.right = box;
    return s;
  }
  float cut = box.lo[dim] + 0.5f * (box.hi[dim] - box.lo[dim]);
  if (!(cut > box.lo[dim])) cut = box.hi[dim];  // neighbouring floats: lo goes left, hi right
  // Hoare partition: left holds coordinates < cut, right the rest; both are non-empty because the
  // box is tight and lo < cut <= hi. Each side's box is gathered on the way.
  std::size_t i = begin, j = end;
  for (;;) {
    while (i < j && points[i][dim] < cut) s.left.add(points[i++]);
    while (i < j && !(points[j - 1][dim] < cut)) s.right.add(points[--j]);
    if (i >= j) break;
    std::swap(points[i], points[j - 1]);
    s.left.add(points[i++]);
    s.right.add(points[--j]);
  }
  s.middle = i;
  return s;
}

TreeNode innerNode(const Split& s, std::uint32_t leftChild) {
  TreeNode n;
  n.low = s.left.hi[s.dim];
  n.high = s.right.lo[s.dim];
  n.first = leftChild;
  n.dimOrCount = s.dim;
  return n;
}

TreeNode leafNode(std::size_t begin, std::size_t count) {
  TreeNode n;
  n.first = static_cast<std::uint32_t>(begin);
  n.dimOrCount = TreeNode::kLeaf | static_cast<std::uint32_t>(count << 2);
  return n;
}

// Serial subtree of [begin, end) rooted at nodes[at]; children are appended to `nodes`.
void buildSerial(TreePoint* points, std::size_t leafSize, std::vector<TreeNode>& nodes, std::size_t at,
                 std::size_t begin, std::size_t end, const Box& box) {
  if (end - begin <= leafSize) {
    nodes[at] = leafNode(begin, end - begin);
    return;
  }
  const Split s = split(points, begin, end, box);
  const std::size_t left = nodes.size();
  nodes.resize(left + 2);
  nodes[at] = innerNode(s, static_cast<std::uint32_t>(left));
  buildSerial(points, leafSize, nodes, left, begin, s.middle, s.left);
  buildSerial(points, leafSize, nodes, left + 1, s.middle, end, s.right);
}

// A big node built in parallel: either two parts or, below kParallelPoints, one serial subtree
// with local node indices (its root at 0), renumbered when the parts are joined.
struct Part {
  TreeNode node;
  std::unique_ptr<Part> left, right;
  std::vector<TreeNode> subtree;
};

std::unique_ptr<Part> buildParallel(TreePoint* points, std::size_t leafSize, std::size_t begin, std::size_t end,
                                    const Box& box) {
  auto part = std::make_unique<Part>();
  if (end - begin <= std::max(kParallelPoints, leafSize)) {
    part->subtree.resize(1);
    buildSerial(points, leafSize, part->subtree, 0, begin, end, box);
    return part;
  }
  const Split s = split(points, begin, end, box);
  part->node = innerNode(s, 0);
  tbb::parallel_invoke([&] { part->left = buildParallel(points, leafSize, begin, s.middle, s.left); },
                       [&] { part->right = buildParallel(points, leafSize, s.middle, end, s.right); });
  return part;
}

// Writes `part` into nodes[at], appending its descendants.
void join(const Part& part, std::vector<TreeNode>& nodes, std::size_t at) {
  if (part.subtree.empty()) {
    const std::size_t left = nodes.size();
    nodes.resize(left + 2);
    nodes[at] = part.node;
    nodes[at].first = static_cast<std::uint32_t>(left);
    join(*part.left, nodes, left);
    join(*part.right, nodes, left + 1);
    return;
  }
  // Local node i >= 1 goes to nodes.size() + i - 1; the local root replaces nodes[at].
  const std::size_t offset = nodes.size() - 1;
  auto renumbered = [offset](TreeNode n) {
    if (!n.isLeaf()) n.first += static_cast<std::uint32_t>(offset);
    return n;
  };
  nodes[at] = renumbered(part.subtree[0]);
  for (std::size_t i = 1; i < part.subtree.size(); ++i) nodes.push_back(renumbered(part.subtree[i]));
}

bool finite(const core::Vec3f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

// The finite points with their ids, in cloud order, and their bounding box.
Box copyFinitePoints(const core::PointCloud& cloud, core::Array<TreePoint>& out) {
  const std::size_t n = cloud.pointCount();
  const std::size_t blocks = (n + kFillBlock - 1) / kFillBlock;
  std::vector<std::size_t> start(blocks + 1, 0);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t count = 0;
    for (std::size_t i = b * kFillBlock; i < std::min(n, (b + 1) * kFillBlock); ++i)
      count += finite(cloud.positions[i]);
    start[b + 1] = count;
  });
  for (std::size_t b = 0; b < blocks; ++b) start[b + 1] += start[b];
  out.resize(start[blocks]);
  std::vector<Box> boxes(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    std::size_t at = start[b];
    for (std::size_t i = b * kFillBlock; i < std::min(n, (b + 1) * kFillBlock); ++i) {
      const core::Vec3f& p = cloud.positions[i];
      if (!finite(p)) continue;
      out[at] = {p.x, p.y, p.z, static_cast<std::uint32_t>(i)};
      boxes[b].add(out[at++]);
    }
  });
  Box all;
  for (const Box& b : boxes) all.add(b);
  return all;
}

}  // namespace

TreeLayout buildTreeLayout(const core::PointCloud& cloud, std::size_t leafSize) {
  TreeLayout layout;
  const Box box = copyFinitePoints(cloud, layout.points);
  if (layout.points.empty()) return layout;
  std::copy(box.lo, box.lo + 3, layout.boundsMin);
  std::copy(box.hi, box.hi + 3, layout.boundsMax);
  const auto root =
      buildParallel(layout.points.data(), std::max<std::size_t>(1, leafSize), 0, layout.points.size(), box);
  layout.nodes.reserve(4 * layout.points.size() / std::max<std::size_t>(1, leafSize) + 1);
  layout.nodes.resize(1);
  join(*root, layout.nodes, 0);
  for (std::uint32_t i = 0; i < layout.nodes.size(); ++i) {
    if (layout.nodes[i].isLeaf()) layout.leaves.push_back(i);
  }
  std::sort(layout.leaves.begin(), layout.leaves.end(),
            [&](std::uint32_t a, std::uint32_t b) { return layout.nodes[a].first < layout.nodes[b].first; });
  return layout;
}

}  // namespace pcan::spatial::detail
