// Octree build: Morton codes, a parallel radix sort, then the nodes level by level (octree.h tells
// why sorted codes give the tree). Queries are in octree_query.cpp.
//
// The sort is most-significant digit first: one parallel pass over all points by the top 12 code
// bits (octree levels 1-4) computes the codes from the positions and scatters them into 4096 runs;
// each run is then sorted on its own, runs in parallel, by further 9-bit passes (three levels)
// while it is long and std::sort once it is short. A run skips straight to the level where its
// codes first differ, so clustered or coincident points cost no empty passes. Every pass is stable
// and the first one reads the points in id order, so equal codes stay in id order, as std::sort's
// (code, id) order has them. Passes start on level boundaries, so each run they leave is the whole
// of one cell; the octree leaves runs of at most maxPointsPerLeaf points unsorted, since such a
// cell lies within one leaf.
#include "spatial/octree.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <utility>

namespace pcan::spatial {

namespace {

constexpr std::uint32_t kCellsPerAxis = std::uint32_t{1} << Octree::kMaxDepth;
constexpr int kCodeBits = 3 * Octree::kMaxDepth;
constexpr int kTopDigitBits = 12;                // 4096 runs: plenty to share between the cores
constexpr int kDigitBits = 9;                    // within a run: three levels, a histogram in L1
constexpr std::size_t kSortBelow = 192;          // shorter runs: std::sort beats another pass
constexpr std::size_t kParallelAbove = 1 << 16;  // longer runs: passes and sub-runs in parallel
constexpr std::size_t kPrefetchAhead = 16;       // points, when reading positions in Morton order
constexpr std::size_t kCountOctantsUpTo = 512;   // smaller nodes: one counting pass beats 7 searches

// Moves bit i of the low 21 bits of v to bit 3i.
std::uint64_t spreadBits(std::uint32_t v) {
  std::uint64_t x = v & (kCellsPerAxis - 1);
  x = (x | x << 32) & 0x001f00000000ffffull;
  x = (x | x << 16) & 0x001f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

std::uint64_t interleave(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadBits(x) | spreadBits(y) << 1 | spreadBits(z) << 2;
}

// Positions to Morton codes over the bounding cube of the finite points.
class CodeMap {
 public:
  explicit CodeMap(const core::PointCloud& cloud) {
    using Box = std::pair<Eigen::Array3f, Eigen::Array3f>;
    const float inf = std::numeric_limits<float>::infinity();
    const Box empty{Eigen::Array3f::Constant(inf), Eigen::Array3f::Constant(-inf)};
    const auto& pos = cloud.positions;
    const Box box = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, pos.size(), 1 << 14), empty,
        [&](const tbb::blocked_range<std::size_t>& r, Box b) {
          for (std::size_t i = r.begin(); i < r.end(); ++i) {
            const core::Vec3f& p = pos[i];
            if ((p.x - p.x) + (p.y - p.y) + (p.z - p.z) != 0.0f) continue;  // NaN or infinite
            b.first = b.first.min(Eigen::Array3f(p.x, p.y, p.z));
            b.second = b.second.max(Eigen::Array3f(p.x, p.y, p.z));
          }
          return b;
        },
        [](const Box& a, const Box& b) {
          return Box{a.first.min(b.first), a.second.max(b.second)};
        });
    if (box.first.x() > box.second.x()) return;  // no finite point: every code is 0
    m_min = box.first;
    const float side = (box.second - box.first).maxCoeff();
    m_cellsPerMetre = side > 0 ? static_cast<float>(kCellsPerAxis) / side : 0.0f;
  }

  [[nodiscard]] std::uint64_t code(const core::Vec3f& p) const {
    return interleave(cell(p.x - m_min.x()), cell(p.y - m_min.y()), cell(p.z - m_min.z()));
  }
  [[nodiscard]] const Eigen::Array3f& min() const { return m_min; }
  [[nodiscard]] float cellsPerMetre() const { return m_cellsPerMetre; }

 private:
  [[nodiscard]] std::uint32_t cell(float offsetM) const { return detail::cellCoordinate(offsetM, m_cellsPerMetre); }

  Eigen::Array3f m_min = Eigen::Array3f::Zero();
  float m_cellsPerMetre = 0.0f;
};

// 12 bytes, not 16: the sort's records are its peak memory (issue 16: 106 M points).
struct [[gnu::packed]] Keyed {
  std::uint64_t code;
  std::uint32_t id;
  friend bool operator<(const Keyed& a, const Keyed& b) { return a.code < b.code || (a.code == b.code && a.id < b.id); }
};

// The `bits` wide digit whose lowest bit is `shift`; a negative shift pads the code with zeros below.
std::uint32_t digitAt(std::uint64_t code, int shift, int bits) {
  const std::uint64_t aligned = shift >= 0 ? code >> shift : code << -shift;
  return static_cast<std::uint32_t>(aligned & ((std::uint64_t{1} << bits) - 1));
}

// Runs body(c) for c in [0, chunks), in parallel unless there is a single chunk.
template <class Body>
void forChunks(std::size_t chunks, const Body& body) {
  if (chunks == 1) return body(std::size_t{0});
  tbb::parallel_for(std::size_t{0}, chunks, body);
}

// One stable counting-sort pass of item(0..n-1) into `out` by the digit at `shift`. Each chunk
// counts its digits, then writes to the slots its counts reserve: no atomics, and the result does
// not depend on the number of threads. Returns where each digit's run starts (2^bits + 1 entries).
template <class ItemAt>
std::vector<std::size_t> scatterByDigit(std::size_t n, int shift, int bits, const ItemAt& item, Keyed* out) {
  const std::size_t digits = std::size_t{1} << bits;
  const auto threads = static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  const std::size_t chunks = std::clamp<std::size_t>(n / kParallelAbove, 1, 4 * threads);
  const std::size_t chunkSize = (n + chunks - 1) / chunks;
  std::vector<std::size_t> slot(chunks * digits, 0);
  forChunks(chunks, [&](std::size_t c) {
    std::size_t* count = &slot[c * digits];
    for (std::size_t i = c * chunkSize; i < std::min(n, (c + 1) * chunkSize); ++i) {
      ++count[digitAt(item(i).code, shift, bits)];
    }
  });
  std::vector<std::size_t> runStart(digits + 1);
  std::size_t at = 0;
  for (std::size_t d = 0; d < digits; ++d) {
    runStart[d] = at;
    for (std::size_t c = 0; c < chunks; ++c) at += std::exchange(slot[c * digits + d], at);
  }
  runStart[digits] = n;
  forChunks(chunks, [&](std::size_t c) {
    std::size_t* next = &slot[c * digits];
    for (std::size_t i = c * chunkSize; i < std::min(n, (c + 1) * chunkSize); ++i) {
      const Keyed k = item(i);
      out[next[digitAt(k.code, shift, bits)]++] = k;
    }
  });
  return runStart;
}

void sortRun(Keyed* run, std::size_t n, std::size_t unsortedUpTo);

// Sorts each run between consecutive runStart entries, in parallel when the runs are long.
void sortRuns(Keyed* data, const std::vector<std::size_t>& runStart, std::size_t unsortedUpTo, bool isParallel) {
  const auto sortOne = [&](std::size_t r) { sortRun(data + runStart[r], runStart[r + 1] - runStart[r], unsortedUpTo); };
  if (!isParallel) {
    for (std::size_t r = 0; r + 1 < runStart.size(); ++r) sortOne(r);
    return;
  }
  tbb::parallel_for(std::size_t{0}, runStart.size() - 1, sortOne);
}

// Sorts run[0, n), the points of one cell, unless there are at most unsortedUpTo of them.
void sortRun(Keyed* run, std::size_t n, std::size_t unsortedUpTo) {
  if (n <= unsortedUpTo) return;
  if (n <= kSortBelow) return std::sort(run, run + n);
  std::uint64_t differing = 0;
  for (std::size_t i = 1; i < n; ++i) differing |= run[i].code ^ run[0].code;
  if (differing == 0) return;  // equal codes, already in id order
  // The digit ends with the level of the highest differing bit (3 bits a level, x lowest).
  const int highest = static_cast<int>(std::bit_width(differing)) - 1;
  const int shift = highest / 3 * 3 + 3 - kDigitBits;
  // A run under kParallelAbove fits in L2 and its scratch comes from malloc's reused memory.
  core::Array<Keyed> scratch(n);
  const auto runStart = scatterByDigit(
      n, shift, kDigitBits, [run](std::size_t i) { return run[i]; }, scratch.data());
  std::copy(scratch.begin(), scratch.end(), run);
  sortRuns(run, runStart, unsortedUpTo, n >= kParallelAbove);
}

// Every point's (code, id), sorted, except within cells of at most unsortedUpTo points.
core::Array<Keyed> sortByCode(const core::PointCloud& cloud, const CodeMap& map, std::size_t unsortedUpTo) {
  const std::size_t n = cloud.pointCount();
  core::Array<Keyed> sorted(n);
  // Codes computed again in the scattering pass rather than kept from the counting one: an array of
  // them would be 8 bytes a point beside the records, the build's peak (issue 16: 106 M points).
  const auto item = [&](std::size_t i) { return Keyed{map.code(cloud.positions[i]), static_cast<std::uint32_t>(i)}; };
  const auto runStart = scatterByDigit(n, kCodeBits - kTopDigitBits, kTopDigitBits, item, sorted.data());
  sortRuns(sorted.data(), runStart, unsortedUpTo, true);
  return sorted;
}

// The ids of the records into `order`, the records' pages given back behind the copy, so that
// both are never whole at once (12 + 4 bytes a point: 12 at most).
void takeIds(core::Array<Keyed>& sorted, core::Array<std::uint32_t>& order) {
  constexpr std::size_t kBlock = std::size_t{1} << 20;  // records: 12 MiB
  order.resize(sorted.size());
  const std::size_t blocks = (sorted.size() + kBlock - 1) / kBlock;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t begin = b * kBlock, end = std::min(sorted.size(), begin + kBlock);
    for (std::size_t i = begin; i < end; ++i) order[i] = sorted[i].id;
    core::releasePages(sorted.data() + begin, (end - begin) * sizeof(Keyed));
  });
  core::Array<Keyed>().swap(sorted);
}

using Node = Octree::Node;

// Inverted, so that it holds nothing and any union with it is the other box.
Aabb emptyBox() {
  const float inf = std::numeric_limits<float>::infinity();
  return {Eigen::Vector3f::Constant(inf), Eigen::Vector3f::Constant(-inf)};
}

// Where the runs of a node's eight octants start in the sorted codes (bound[8] = node.end).
struct Split {
  std::array<std::uint32_t, 9> bound;
  std::uint8_t childCount;
};

Split splitNode(const Keyed* sorted, const Node& node) {
  const int shift = 3 * (Octree::kMaxDepth - 1 - node.depth);
  const auto octantOf = [&](const Keyed& k) { return static_cast<std::uint32_t>((k.code >> shift) & 7); };
  Split s{};
  s.bound[0] = node.begin;
  s.bound[8] = node.end;
  if (node.pointCount() <= kCountOctantsUpTo) {
    std::array<std::uint32_t, 8> count{};
    for (std::uint32_t k = node.begin; k < node.end; ++k) ++count[octantOf(sorted[k])];
    for (std::size_t o = 1; o < 8; ++o) s.bound[o] = s.bound[o - 1] + count[o - 1];
  } else {
    for (std::uint32_t octant = 1; octant < 8; ++octant) {
      const Keyed* from = sorted + s.bound[octant - 1];
      const Keyed* to =
          std::partition_point(from, sorted + node.end, [&](const Keyed& k) { return octantOf(k) < octant; });
      s.bound[octant] = static_cast<std::uint32_t>(to - sorted);
    }
  }
  for (std::size_t o = 0; o < 8; ++o) {
    if (s.bound[o + 1] > s.bound[o]) ++s.childCount;
  }
  return s;
}

template <class Body>
void forNodes(std::size_t begin, std::size_t end, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 256), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) body(i);
  });
}

// The nodes breadth first, one parallel pass per level; returns where each depth starts (and, last,
// the node count). Bounds are left to fillBounds.
std::vector<std::size_t> buildLevels(const Keyed* sorted, std::size_t n, std::uint32_t maxPointsPerLeaf,
                                     core::Array<Node>& nodes) {
  nodes.reserve(n / 8 + 64);  // the benchmark scene needs n / 15: rarely regrown
  nodes.push_back(Node{emptyBox(), 0, static_cast<std::uint32_t>(n), 0, 0, 0});
  std::vector<std::size_t> levelStart{0};
  std::vector<Split> splits;
  for (std::size_t begin = 0, end = 1; begin < end;) {
    splits.resize(end - begin);
    forNodes(begin, end, [&](std::size_t i) {
      const Node& node = nodes[i];
      const bool isLeaf = node.pointCount() <= maxPointsPerLeaf || node.depth == Octree::kMaxDepth;
      splits[i - begin] = isLeaf ? Split{} : splitNode(sorted, node);
    });
    // The children of this level follow it, grouped by parent in the parents' order.
    std::size_t next = end;
    for (std::size_t i = begin; i < end; ++i) {
      nodes[i].childCount = splits[i - begin].childCount;
      nodes[i].firstChild = nodes[i].childCount > 0 ? static_cast<std::uint32_t>(next) : 0;
      next += nodes[i].childCount;
    }
    nodes.resize(next);
    forNodes(begin, end, [&](std::size_t i) {
      const Split& s = splits[i - begin];
      std::uint32_t child = nodes[i].firstChild;
      const auto depth = static_cast<std::uint8_t>(nodes[i].depth + 1);
      for (std::size_t o = 0; o < 8; ++o) {
        if (s.bound[o + 1] > s.bound[o]) nodes[child++] = Node{emptyBox(), s.bound[o], s.bound[o + 1], 0, 0, depth};
      }
    });
    levelStart.push_back(end);
    begin = std::exchange(end, next);
  }
  return levelStart;
}

// Tight boxes from the deepest level up: a leaf's from its points, a parent's from its children.
void fillBounds(const core::PointCloud& cloud, const std::vector<std::size_t>& levelStart, core::Array<Node>& nodes,
                std::span<const std::uint32_t> order) {
  for (std::size_t level = levelStart.size() - 1; level-- > 0;) {
    forNodes(levelStart[level], levelStart[level + 1], [&](std::size_t i) {
      Node& node = nodes[i];
      Eigen::Array3f lo = node.bounds.min.array(), hi = node.bounds.max.array();
      if (node.isLeaf()) {
        for (std::uint32_t k = node.begin; k < node.end; ++k) {
          // The reads are random (points come in file order); run ahead of them, past the leaf too.
          if (k + kPrefetchAhead < order.size()) __builtin_prefetch(&cloud.positions[order[k + kPrefetchAhead]]);
          const core::Vec3f& p = cloud.positions[order[k]];
          lo = lo.min(Eigen::Array3f(p.x, p.y, p.z));
          hi = hi.max(Eigen::Array3f(p.x, p.y, p.z));
        }
      }
      for (std::uint32_t c = node.firstChild; c < node.firstChild + node.childCount; ++c) {
        lo = lo.min(nodes[c].bounds.min.array());
        hi = hi.max(nodes[c].bounds.max.array());
      }
      node.bounds = {lo.matrix(), hi.matrix()};
    });
  }
}

}  // namespace

std::uint64_t mortonEncode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return interleave(x, y, z);
}

core::Array<std::uint32_t> mortonOrder(const core::PointCloud& cloud) {
  core::Array<Keyed> sorted = sortByCode(cloud, CodeMap(cloud), 1);
  core::Array<std::uint32_t> order;
  takeIds(sorted, order);
  return order;
}

Octree::Octree(const core::PointCloud& cloud, std::uint32_t maxPointsPerLeaf)
    : m_cloud(&cloud), m_maxPointsPerLeaf(std::max<std::uint32_t>(maxPointsPerLeaf, 1)) {
  const CodeMap map(cloud);
  m_cubeMin = map.min().matrix();
  m_cellsPerMetre = map.cellsPerMetre();
  core::Array<Keyed> sorted = sortByCode(cloud, map, m_maxPointsPerLeaf);
  const auto levelStart = buildLevels(sorted.data(), sorted.size(), m_maxPointsPerLeaf, m_nodes);
  takeIds(sorted, m_order);
  fillBounds(cloud, levelStart, m_nodes, m_order);
}

}  // namespace pcan::spatial
