#include "simulation/surfaces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "core/primitive_geometry.h"
#include "simulation/scene.h"

namespace pcan::simulation {
namespace {

using Eigen::Vector3d;

// The first sign change of the primitive's signed distance along the ray, found by fine marching:
// an intersection computed without the code under test (bounded surfaces checked separately).
std::optional<double> marchToSurface(const core::Primitive& p, const Ray& ray, double maxDistance) {
  const double step = 1e-4;
  double prev = core::primitiveSignedDistance(p, ray.origin);
  for (double t = step; t <= maxDistance; t += step) {
    const double d = core::primitiveSignedDistance(p, ray.origin + t * ray.direction);
    if ((d > 0) != (prev > 0)) return t;
    prev = d;
  }
  return std::nullopt;
}

std::vector<SurfaceShape> shapes() {
  return {
      SphereSurface{{0.3, -0.2, 0.1}, 0.6},
      CylinderSurface{{-1, 0.2, 0}, Vector3d(1, 0.3, 0.1).normalized(), 0.35, 2.5},
      ConeSurface{{0.1, 0.2, 1.0}, Vector3d(0.1, 0, -1).normalized(), 0.5, 0.2, 1.4},
      TorusSurface{{0, 0.1, 0}, Vector3d(0.2, 1, 0).normalized(), 0.7, 0.2},
  };
}

// Random rays from points around the shape toward points of its bounding box: every hit lies on
// the primitive, with its normal, and where the surface is the whole primitive agrees with marching.
TEST(Surfaces, HitsLieOnTheirPrimitiveWithItsNormal) {
  std::mt19937 rng(21);  // seed 21
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const SurfaceShape& shape : shapes()) {
    const core::Primitive primitive = primitiveOf(shape);
    const auto [lo, hi] = boundsOf(shape);
    int hits = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vector3d from(3 * u(rng), 3 * u(rng), 3 * u(rng));
      const Vector3d to = lo + (0.5 * (Vector3d(u(rng), u(rng), u(rng)) + Vector3d::Ones())).cwiseProduct(hi - lo);
      const Ray ray{from, (to - from).normalized()};
      const auto hit = intersect(shape, ray, 1e-6, 20.0);
      if (!hit) continue;
      ++hits;
      const Vector3d p = ray.origin + hit->distance * ray.direction;
      ASSERT_NEAR(core::primitiveSignedDistance(primitive, p), 0.0, 1e-6) << "ray " << i;
      const Vector3d truth = core::primitiveNormalAt(primitive, p);
      ASSERT_GT(std::abs(hit->normal.dot(truth)), 1.0 - 1e-6) << "ray " << i;
      // No closer crossing of the unbounded primitive is missed unless the bounded surface excludes it.
      const auto marched = marchToSurface(primitive, ray, hit->distance + 1e-3);
      ASSERT_TRUE(marched.has_value());
      if (std::holds_alternative<SphereSurface>(shape) || std::holds_alternative<TorusSurface>(shape)) {
        ASSERT_NEAR(*marched, hit->distance, 2e-4) << "ray " << i;
      }
    }
    EXPECT_GT(hits, 600) << primitive.parameters[0];
  }
}

TEST(Surfaces, PatchHolesLetRaysThrough) {
  PlanarPatch wall;
  wall.origin = {0, 0, 0};
  wall.u = Vector3d::UnitX();
  wall.v = Vector3d::UnitZ();  // normal u x v = -y
  wall.areas = {{0, 0, 4, 3}};
  wall.holes = {{1, 1, 2, 2}};
  const Vector3d toWall = Vector3d::UnitY();
  EXPECT_TRUE(intersect(wall, {{0.5, -1, 0.5}, toWall}, 0, 10).has_value());
  EXPECT_FALSE(intersect(wall, {{1.5, -1, 1.5}, toWall}, 0, 10).has_value());   // the window
  EXPECT_FALSE(intersect(wall, {{4.5, -1, 1.5}, toWall}, 0, 10).has_value());   // beside the wall
  EXPECT_FALSE(intersect(wall, {{0.5, -1, 0.5}, toWall}, 0, 0.5).has_value());  // beyond the range
  const auto hit = intersect(wall, {{0.5, -2, 0.5}, toWall}, 0, 10);
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->distance, 2.0);
  EXPECT_EQ(primitiveOf(wall).parameters[1], -1.0);
}

TEST(Scene, BoxFacesPointOutwardAndTheNearestSurfaceWins) {
  Scene scene;
  scene.addBox({"box", "box", {1, 2, 3}, 0.5f}, {0, 0, 1}, {0.5, 0.25, 1}, std::numbers::pi / 2);
  scene.add({"ball", "ball", {4, 5, 6}, 0.5f}, SphereSurface{{0, -3, 1}, 0.5});
  ASSERT_EQ(scene.surfaces().size(), 7u);
  // Turned by 90 degrees, the box's 0.5 m half size lies along y: its face at y = -0.5 faces -y.
  const auto hit = scene.castRay({{0, -5, 1}, Vector3d::UnitY()}, 20);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 1.5, 1e-12);  // the ball in front of the box
  EXPECT_EQ(scene.surfaces()[hit->surface].objectName, "ball");
  const auto behind = scene.castRay({{0, -2, 1}, Vector3d::UnitY()}, 20);
  ASSERT_TRUE(behind.has_value());
  EXPECT_NEAR(behind->distance, 1.5, 1e-12);
  EXPECT_LT((behind->normal - -Vector3d::UnitY()).norm(), 1e-12);
  for (const SceneSurface& s : scene.surfaces()) {
    if (s.objectName != "box") continue;
    const core::Primitive p = primitiveOf(s.shape);
    // Every face's outward normal points away from the box centre (0, 0, 1).
    EXPECT_LT(p.parameters[0] * 0 + p.parameters[1] * 0 + p.parameters[2] * 1 + p.parameters[3], 0.0);
  }
}

}  // namespace
}  // namespace pcan::simulation
