#pragma once
// Octree: axis-aligned box, oriented box, sphere and frustum queries over a PointCloud's positions,
// and the level-of-detail structure for drawing (issue 3). Coordinates are the cloud's local float
// offsets, metres.
//
// How it is built: every point gets a 63-bit Morton code, the bits of its three 21-bit cell
// coordinates in the cloud's bounding cube interleaved (x in bit 0, y in bit 1, z in bit 2, then
// bit 1 of x in bit 3, ...). Sorted by code, the points of every octree cell are one contiguous
// run, at every depth: the cell of depth d holding a point is the run of codes sharing its top 3d
// bits. So the tree is read off the sorted codes level by level (the eight child runs of a node
// found by binary search, or by counting in small nodes) and no point moves again; order() is that
// sorted permutation (except that the points within a leaf are in any order: nothing needs them
// sorted there).
//
// Level of detail: a node's points are the run order()[begin, end), and a run in Morton order walks
// all of the node's sub-cells in turn (down to its leaves), so every k-th entry of the run is an
// even subsample of the node: drawing a stride of each visible node's range is a level of detail,
// and the nodes of one depth form a contiguous slice of nodes() (they are stored breadth first).
//
// Queries descend only into nodes whose bounds meet the shape, take nodes that lie wholly inside
// it as their whole run (no per-point test), and test single points only in leaves that straddle
// its surface. The answer is exact: a point is returned if and only if shape.contains(point) is
// true, evaluated in float as written below (node tests leave a margin for rounding).
//
// Lifetime: the cloud must outlive the tree and its positions must not change while it exists.
// Thread safety: any number of concurrent queries; the build itself runs on every core oneTBB has.
// Build: O(n) radix passes plus O(n log n) only within small runs; about 0.13 s for 5 M points on
// two cores (docs/performance.md). At most 2^32 - 1 points.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/array.h"
#include "core/point_cloud.h"
#include "spatial/neighbour_index.h"

namespace pcan::spatial {

// ---- query shapes: contains() defines the answer of each query --------------------------------

// Axis-aligned box, metres, bounds inclusive. min > max on some axis holds nothing.
struct Aabb {
  Eigen::Vector3f min, max;
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  // Whether the two share a point (a face or corner touching counts).
  [[nodiscard]] bool meets(const Aabb& other) const {
    return (min.array() <= other.max.array()).all() && (other.min.array() <= max.array()).all();
  }
};

// Box with centre, axes (columns: unit length, orthogonal) and half extents along them, metres.
struct OrientedBox {
  Eigen::Vector3f centre;
  Eigen::Matrix3f axes;
  Eigen::Vector3f halfExtents;
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f local = axes.transpose() * (p - centre);
    return (local.array().abs() <= halfExtents.array()).all();
  }
};

// Ball: points at distance <= radius (metres) from the centre; a negative radius holds nothing.
struct Sphere {
  Eigen::Vector3f centre;
  float radius;
  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const {
    const Eigen::Vector3f d = p - centre;
    return radius >= 0 && d.x() * d.x() + d.y() * d.y() + d.z() * d.z() <= radius * radius;
  }
};

// Six planes with inward normals: p is inside when planes[i].head<3>().dot(p) + planes[i][3] >= 0
// for every i. A rectangle on screen selects the points of the frustum of its view-projection.
struct Frustum {
  std::array<Eigen::Vector4f, 6> planes;  // left, right, bottom, top, near, far

  // Gribb-Hartmann: the planes of OpenGL's clip volume -w <= x, y, z <= w under viewProjection
  // (clip = viewProjection * (p, 1)), each scaled to a unit normal, so planes[i] gives distances
  // in metres. Example: for a perspective camera at the origin looking down -z with near 0.1,
  // far 100, (0, 0, -5) is inside and (0, 0, 5) and (0, 0, -200) are not.
  [[nodiscard]] static Frustum fromViewProjection(const Eigen::Matrix4f& viewProjection);

  [[nodiscard]] bool contains(const Eigen::Vector3f& p) const {
    for (const Eigen::Vector4f& plane : planes) {
      if (!(plane.head<3>().dot(p) + plane[3] >= 0)) return false;
    }
    return true;
  }
};

// ---- Morton order -----------------------------------------------------------------------------

// Interleaves the low 21 bits of three cell coordinates: bit i of x goes to bit 3i, of y to 3i+1,
// of z to 3i+2. Example: mortonEncode(1, 0, 0) = 1, (0, 1, 0) = 2, (0, 0, 1) = 4, (2, 0, 0) = 8.
[[nodiscard]] std::uint64_t mortonEncode(std::uint32_t x, std::uint32_t y, std::uint32_t z);

// The point ids sorted by Morton code over the cloud's bounding cube (the bounds of its finite
// points, grown to a cube of their largest side, 2^21 cells a side), ties by id. Octree::order()
// is the same but for the order within each leaf. Neighbours in the order are near in space, so
// reordering a cloud's arrays by it makes spatial work cache-friendly (queries read positions in
// place, so their leaf tests become sequential reads). Both cores.
// Example: the 8 corners of the unit cube given in any order come back as (0,0,0), (1,0,0),
// (0,1,0), (1,1,0), (0,0,1), (1,0,1), (0,1,1), (1,1,1).
[[nodiscard]] core::Array<std::uint32_t> mortonOrder(const core::PointCloud& cloud);

namespace detail {
// The cell coordinate along one axis of an offset from the cube's corner, as the codes take it
// (2^21 cells a side: Octree::kMaxDepth).
constexpr std::uint32_t cellCoordinate(float offsetM, float cellsPerMetre) {
  constexpr std::uint32_t kCells = std::uint32_t{1} << 21;
  const float c = offsetM * cellsPerMetre;
  if (!(c >= 0.0f)) return 0;  // also NaN: a float-to-int cast of it would be undefined
  return c < static_cast<float>(kCells) ? static_cast<std::uint32_t>(c) : kCells - 1;
}
}  // namespace detail

// ---- the tree ---------------------------------------------------------------------------------

class Octree final : public NeighbourIndex {
 public:
  static constexpr int kMaxDepth = 21;  // one level per bit of the cell coordinates
  static constexpr std::uint32_t kDefaultMaxPointsPerLeaf = 64;

  struct Node {
    Aabb bounds;               // tight box of the node's points (not its cell); inverted when empty
    std::uint32_t begin, end;  // the node's points are order()[begin, end)
    std::uint32_t firstChild;  // index in nodes() of the first child (0 for a leaf)
    std::uint8_t childCount;   // 0 for a leaf; the children are nodes()[firstChild, +childCount)
    std::uint8_t depth;        // 0 at the root, at most kMaxDepth

    [[nodiscard]] bool isLeaf() const { return childCount == 0; }
    [[nodiscard]] std::uint32_t pointCount() const { return end - begin; }
  };

  // Builds over all points of `cloud`. A node becomes a leaf when it holds at most
  // maxPointsPerLeaf points (0 counts as 1) or is at kMaxDepth (coincident points, or points closer
  // than the cube's side / 2^21). Children are the non-empty octants of their parent's cell, in
  // Morton order; a parent whose points all lie in one octant has a single child. An empty cloud
  // gives a root with no points.
  explicit Octree(const core::PointCloud& cloud, std::uint32_t maxPointsPerLeaf = kDefaultMaxPointsPerLeaf);
  Octree(const Octree&) = delete;
  Octree& operator=(const Octree&) = delete;
  Octree(Octree&&) noexcept = default;
  Octree& operator=(Octree&&) noexcept = default;

  [[nodiscard]] std::size_t pointCount() const override { return m_order.size(); }
  [[nodiscard]] std::uint32_t maxPointsPerLeaf() const { return m_maxPointsPerLeaf; }
  // Breadth first: the root, then the nodes of depth 1, of depth 2, ...
  [[nodiscard]] std::span<const Node> nodes() const { return {m_nodes.data(), m_nodes.size()}; }
  [[nodiscard]] const Node& root() const { return m_nodes.front(); }
  // order()[i] is a point id; every id appears once. The leaves follow each other in Morton order
  // (mortonOrder() within a leaf's range holds the same ids, maybe in another order).
  [[nodiscard]] std::span<const std::uint32_t> order() const { return {m_order.data(), m_order.size()}; }

  // Each query clears `out` and fills it with the ids of the points the shape contains, in no
  // particular order. Output parameters so that a caller running one query per frame reuses the
  // buffer's capacity. Example: points (0,0,0), (1,0,0), (5,0,0); boxQuery({(0,0,0), (1,1,1)})
  // gives ids 0 and 1 (bounds are inclusive); sphereQuery({(5,0,0), 4}) gives 1 and 2.
  void boxQuery(const Aabb& box, std::vector<std::uint32_t>& out) const;
  void orientedBoxQuery(const OrientedBox& box, std::vector<std::uint32_t>& out) const;
  void sphereQuery(const Sphere& sphere, std::vector<std::uint32_t>& out) const;
  void frustumQuery(const Frustum& frustum, std::vector<std::uint32_t>& out) const;

  // NeighbourIndex: the same answers as KdTree's over the cloud's own positions, without the
  // tree's copy of them (1.25-1.5 times its time a query: the leaves are larger and their
  // positions read where the cloud keeps them).
  using NeighbourIndex::knn;
  std::size_t knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                  float* squaredDistances) const override;
  std::size_t knnWithin(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                        float* squaredDistances) const override;
  // Starts from the deepest node of the hint's path whose cell holds the whole ball of the bound
  // (every point within it is then that node's), and leaves in the hint the path to the leaf the
  // search reached first.
  std::size_t knnNear(const Eigen::Vector3f& query, std::size_t k, float squaredBound, std::uint32_t* ids,
                      float* squaredDistances, SearchHint& hint) const override;
  // Runs of nearby queries (octree_nearby.cpp): the points of a box around a run are gathered once,
  // each query's k nearest found among them and kept where the box's walls lie beyond the k-th
  // (every point outside is then farther), a knnNear otherwise.
  void knnAlong(std::span<const Eigen::Vector3f> queries, std::size_t k, std::uint32_t* ids, std::uint32_t* counts,
                NearbyWalk& walk) const override;
  using NeighbourIndex::radius;
  void radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
              bool sortByDistance) const override;

 private:
  // The depth of the deepest node of the hint's path whose cell holds the ball (by more than the
  // codes' rounding); 0, the root, when no other does.
  [[nodiscard]] std::size_t startOf(const SearchHint& hint, const float centre[3], float radius) const;
  // The node a search of that ball starts from, the hint cut to the path down to it.
  std::uint32_t startFrom(SearchHint& hint, const float centre[3], float radius) const;
  // The points of the box (inclusive) into the walk's candidates, the search starting where its
  // hint allows and the hint left on the path to the first leaf reached; their count.
  std::size_t gather(const Aabb& box, NearbyWalk& walk) const;

  const core::PointCloud* m_cloud;
  std::uint32_t m_maxPointsPerLeaf;
  Eigen::Vector3f m_cubeMin = Eigen::Vector3f::Zero();  // the codes' cube: its corner and resolution
  float m_cellsPerMetre = 0.0f;
  core::Array<Node> m_nodes;
  core::Array<std::uint32_t> m_order;
};

// A hint's path holds a node of each depth, and the cells' coordinates have one bit a depth.
static_assert(std::tuple_size_v<decltype(SearchHint::path)> == Octree::kMaxDepth + 1);
static_assert(detail::cellCoordinate(1.0f, 1e9f) == (std::uint32_t{1} << Octree::kMaxDepth) - 1);

}  // namespace pcan::spatial
