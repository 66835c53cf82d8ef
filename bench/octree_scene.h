#pragma once
// The seeded input of bench_octree and bench_octree_peers: points on the surfaces of a room
// (20 x 12 x 4 m), eight boxes and five spheres standing in it, each point moved by 3 mm of
// Gaussian noise, plus 5 % outliers anywhere in the room. Surfaces rather than a uniform cube:
// most octree cells are empty and the occupied ones are flat, as in a scan. The same points on
// every run and machine with libstdc++ (std::mt19937, fixed seed; braces fix the order of the draws).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <random>

#include "core/point_cloud.h"
#include "spatial/octree.h"

namespace pcan::bench {

struct SceneBox {
  Eigen::Vector3f min, max;
};

// A point on the surface of `box`, faces chosen by area.
inline Eigen::Vector3f pointOnBox(const SceneBox& box, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const Eigen::Vector3f size = box.max - box.min;
  const float areas[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  const float pick = u(rng) * (areas[0] + areas[1] + areas[2]);
  const int axis = pick < areas[0] ? 0 : (pick < areas[0] + areas[1] ? 1 : 2);
  Eigen::Vector3f p = box.min + size.cwiseProduct(Eigen::Vector3f{u(rng), u(rng), u(rng)});
  p[axis] = u(rng) < 0.5f ? box.min[axis] : box.max[axis];
  return p;
}

inline core::PointCloud makeOctreeScene(std::size_t pointCount, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  const SceneBox room{{0, 0, 0}, {20, 12, 4}};
  SceneBox boxes[8];
  for (auto& b : boxes) {
    const Eigen::Vector3f size{0.5f + 1.5f * u(rng), 0.5f + 1.5f * u(rng), 0.4f + 1.6f * u(rng)};
    const Eigen::Vector3f at{1 + 16 * u(rng), 1 + 9 * u(rng), 0.0f};
    b = {at, at + size};
  }
  Eigen::Vector4f spheres[5];  // centre, radius
  for (auto& s : spheres) {
    const float r = 0.3f + 1.2f * u(rng);
    s = {2 + 16 * u(rng), 2 + 8 * u(rng), r + 0.5f * u(rng), r};
  }
  core::PointCloud cloud;
  cloud.positions.resize(pointCount);
  for (std::size_t i = 0; i < pointCount; ++i) {
    const float kind = u(rng);
    Eigen::Vector3f p;
    if (kind < 0.05f) {
      p = room.min + (room.max - room.min).cwiseProduct(Eigen::Vector3f{u(rng), u(rng), u(rng)});
    } else if (kind < 0.45f) {
      p = pointOnBox(room, rng);
    } else if (kind < 0.75f) {
      p = pointOnBox(boxes[rng() % 8], rng);
    } else {
      const Eigen::Vector4f& s = spheres[rng() % 5];
      const Eigen::Vector3f dir = Eigen::Vector3f{gauss(rng), gauss(rng), gauss(rng)}.normalized();
      p = s.head<3>() + s[3] * dir;
    }
    if (kind >= 0.05f) p += 0.003f * Eigen::Vector3f{gauss(rng), gauss(rng), gauss(rng)};
    cloud.positions[i] = {p.x(), p.y(), p.z()};
  }
  return cloud;
}

// The query box of the benchmarks at scale s in [0, 1]: centred on the floor in the middle of the
// room, the whole room at s = 1. It always straddles the floor, so what it holds grows smoothly.
inline spatial::Aabb sceneBoxOfScale(double s) {
  const Eigen::Vector3f centre(10, 6, 0), half = Eigen::Vector3f(10, 6, 4) * static_cast<float>(s);
  return {centre - half, centre + half};
}

// The scale in [0, 1] at which found(scale), growing with it, first reaches `target` (30 halvings).
template <class Found>
double bisectScale(std::size_t target, const Found& found) {
  double lo = 0, hi = 1;
  for (int step = 0; step < 30; ++step) {
    const double mid = (lo + hi) / 2;
    (found(mid) < target ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace pcan::bench
