#include "simulation/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pcan::simulation {

namespace {

// Distance range (t0, t1) where the ray is inside the box, if any (slab test).
bool rayMeetsBox(const Ray& ray, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double maxRange) {
  double t0 = 0, t1 = maxRange;
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / ray.direction[a];  // +-inf for axis-parallel rays: still correct
    double near = (lo[a] - ray.origin[a]) * inv, far = (hi[a] - ray.origin[a]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

std::uint32_t Scene::add(const SurfaceLook& look, SurfaceShape shape) {
  const auto index = static_cast<std::uint32_t>(m_surfaces.size());
  const auto [lo, hi] = boundsOf(shape);
  m_surfaces.push_back({index + 1, look.className, look.objectName, look.colour, look.reflectivity, std::move(shape)});
  auto it = std::find_if(m_objects.begin(), m_objects.end(),
                         [&](const ObjectBounds& o) { return o.name == look.objectName; });
  if (it == m_objects.end()) {
    m_objects.push_back({look.objectName, lo, hi, {}});
    it = std::prev(m_objects.end());
  }
  it->min = it->min.cwiseMin(lo);
  it->max = it->max.cwiseMax(hi);
  it->surfaces.push_back(index);
  return index + 1;
}

void Scene::addBox(const SurfaceLook& look, const Eigen::Vector3d& centre, const Eigen::Vector3d& halfSize,
                   double yaw) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // For each axis a, the two faces at +-halfSize[a]; (u, v) span the other two axes so that u x v
  // points outward.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (double side : {1.0, -1.0}) {
      PlanarPatch face;
      face.u = r.col(b) * side;
      face.v = r.col(c);
      face.origin = centre + side * halfSize[a] * r.col(a) - face.u * halfSize[b] - face.v * halfSize[c];
      face.areas = {{0, 0, 2 * halfSize[b], 2 * halfSize[c]}};
      add(look, std::move(face));
    }
  }
}

std::optional<SceneHit> Scene::castRay(const Ray& ray, double maxRange) const {
  std::optional<SceneHit> best;
  double limit = maxRange;
  for (const ObjectBounds& object : m_objects) {
    if (!rayMeetsBox(ray, object.min, object.max, limit)) continue;
    for (std::uint32_t s : object.surfaces) {
      if (auto hit = intersect(m_surfaces[s].shape, ray, 1e-6, limit)) {
        limit = hit->distance;
        const Eigen::Vector3d n = hit->normal.dot(ray.direction) > 0 ? -hit->normal : hit->normal;
        best = SceneHit{hit->distance, n, s};
      }
    }
  }
  return best;
}

}  // namespace pcan::simulation
