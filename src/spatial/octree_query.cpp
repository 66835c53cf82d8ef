// Octree queries: one depth-first walk shared by every shape, and a node test per shape.
//
// A node test may call a node Inside only if contains() is true for every point its box can hold,
// in float as contains() computes it, and Outside only if it is false for all of them. The box and
// sphere tests get this exactly: float subtraction, squaring and addition never reverse an order,
// so a point's offset from the centre lies between the box corners' offsets. The oriented box and
// frustum tests project the box onto an axis or plane normal, whose rounding differs from the
// point's; they keep a slack of kSlack times the magnitude of the terms summed, far above the
// rounding error of either side (a few float epsilons), and call what falls in the slack Partial.
#include <cmath>
#include <limits>

#include "spatial/octree.h"

namespace pcan::spatial {

namespace {

constexpr float kSlack = 1e-5f;                                  // about 80 float epsilons
constexpr float kTiny = std::numeric_limits<float>::min();       // products that underflow
constexpr std::size_t kStackSize = 8 * (Octree::kMaxDepth + 1);  // 7 siblings wait per level, at most

enum class Overlap { Outside, Partial, Inside };

float sumOfSquares(const Eigen::Array3f& a) {
  return a.x() * a.x() + a.y() * a.y() + a.z() * a.z();
}

Overlap classify(const Aabb& query, const Aabb& box) {
  if (!query.meets(box)) return Overlap::Outside;
  const bool isInside = (box.min.array() >= query.min.array()).all() && (box.max.array() <= query.max.array()).all();
  return isInside ? Overlap::Inside : Overlap::Partial;
}

Overlap classify(const Sphere& sphere, const Aabb& box) {
  // The same subtraction as Sphere::contains, so a point's offset lies within [lo, hi].
  const Eigen::Array3f lo = (box.min - sphere.centre).array(), hi = (box.max - sphere.centre).array();
  const Eigen::Array3f nearest = lo.max(0.0f).max(-hi);
  const Eigen::Array3f farthest = lo.abs().max(hi.abs());
  const float r2 = sphere.radius * sphere.radius;
  if (sumOfSquares(nearest) > r2) return Overlap::Outside;
  return sumOfSquares(farthest) <= r2 ? Overlap::Inside : Overlap::Partial;
}

// Slab tests along the box's own three axes: exact for Inside, conservative for Outside (a node
// beside an edge or corner of the box may be walked into and then yield no point).
Overlap classify(const OrientedBox& obb, const Aabb& box) {
  // Offsets from the centre first, as contains() takes them, so the slack scales with them.
  const Eigen::Vector3f lo = box.min - obb.centre, hi = box.max - obb.centre;
  const Eigen::Vector3f mid = (lo + hi) * 0.5f, half = (hi - lo) * 0.5f;
  bool isInside = true;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f axis = obb.axes.col(i), absAxis = axis.cwiseAbs();
    const float centre = std::abs(axis.dot(mid));
    const float reach = absAxis.dot(half);
    const float slack = kSlack * (absAxis.dot(mid.cwiseAbs()) + reach) + kTiny;
    if (centre - reach > obb.halfExtents[i] + slack) return Overlap::Outside;
    if (!(centre + reach + slack <= obb.halfExtents[i])) isInside = false;
  }
  return isInside ? Overlap::Inside : Overlap::Partial;
}

// Plane by plane: exact for Inside, conservative for Outside near the frustum's edges.
Overlap classify(const Frustum& frustum, const Aabb& box) {
  const Eigen::Vector3f mid = (box.min + box.max) * 0.5f, half = (box.max - box.min) * 0.5f;
  bool isInside = true;
  for (const Eigen::Vector4f& plane : frustum.planes) {
    const Eigen::Vector3f normal = plane.head<3>(), absNormal = normal.cwiseAbs();
    const float centre = normal.dot(mid) + plane[3];
    const float reach = absNormal.dot(half);
    const float slack = kSlack * (absNormal.dot(mid.cwiseAbs() + half) + std::abs(plane[3])) + kTiny;
    if (centre + reach < -slack) return Overlap::Outside;
    if (!(centre - reach >= slack)) isInside = false;
  }
  return isInside ? Overlap::Inside : Overlap::Partial;
}

// Depth first from the root: Outside nodes are skipped, Inside ones give their whole run, Partial
// leaves test their points one by one.
template <class Shape>
void collect(std::span<const Octree::Node> nodes, std::span<const std::uint32_t> order,
             const core::Array<core::Vec3f>& positions, const Shape& shape, std::vector<std::uint32_t>& out) {
  out.clear();
  if (order.empty()) return;
  std::array<std::uint32_t, kStackSize> stack;
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Octree::Node& node = nodes[stack[--top]];
    const Overlap overlap = classify(shape, node.bounds);
    if (overlap == Overlap::Outside) continue;
    if (overlap == Overlap::Inside) {
      out.insert(out.end(), order.begin() + node.begin, order.begin() + node.end);
    } else if (node.isLeaf()) {
      // The positions lie scattered in file order: ask for all of them before waiting on the first.
      for (std::uint32_t k = node.begin; k < node.end; ++k) __builtin_prefetch(&positions[order[k]]);
      for (std::uint32_t k = node.begin; k < node.end; ++k) {
        const core::Vec3f& p = positions[order[k]];
        if (shape.contains(Eigen::Vector3f(p.x, p.y, p.z))) out.push_back(order[k]);
      }
    } else {
      for (std::uint32_t c = 0; c < node.childCount; ++c) stack[top++] = node.firstChild + c;
    }
  }
}

Eigen::Vector4f normalisedPlane(const Eigen::Vector4f& plane) {
  const float length = plane.head<3>().norm();
  return length > 0 ? Eigen::Vector4f(plane / length) : plane;
}

}  // namespace

Frustum Frustum::fromViewProjection(const Eigen::Matrix4f& viewProjection) {
  const Eigen::Vector4f x = viewProjection.row(0), y = viewProjection.row(1), z = viewProjection.row(2),
                        w = viewProjection.row(3);
  return {{normalisedPlane(w + x), normalisedPlane(w - x), normalisedPlane(w + y), normalisedPlane(w - y),
           normalisedPlane(w + z), normalisedPlane(w - z)}};
}

void Octree::boxQuery(const Aabb& box, std::vector<std::uint32_t>& out) const {
  collect(nodes(), order(), m_cloud->positions, box, out);
}

void Octree::orientedBoxQuery(const OrientedBox& box, std::vector<std::uint32_t>& out) const {
  collect(nodes(), order(), m_cloud->positions, box, out);
}

void Octree::sphereQuery(const Sphere& sphere, std::vector<std::uint32_t>& out) const {
  if (!(sphere.radius >= 0)) return out.clear();  // node tests compare squares, blind to the sign
  collect(nodes(), order(), m_cloud->positions, sphere, out);
}

void Octree::frustumQuery(const Frustum& frustum, std::vector<std::uint32_t>& out) const {
  collect(nodes(), order(), m_cloud->positions, frustum, out);
}

}  // namespace pcan::spatial
