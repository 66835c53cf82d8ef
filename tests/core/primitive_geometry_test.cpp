#include "core/primitive_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pcan::core {
namespace {

using Eigen::Vector3d;

Primitive make(PrimitiveType type, std::initializer_list<double> values) {
  Primitive p;
  p.type = type;
  std::size_t i = 0;
  for (double v : values) p.parameters[i++] = v;
  return p;
}

void expectNear(const Vector3d& a, const Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-9) << a.transpose() << " vs " << b.transpose();
}

TEST(PrimitiveGeometry, PlaneDistanceIsSignedAlongItsNormal) {
  const Primitive plane = make(PrimitiveType::Plane, {0, 0, 1, -2});  // z = 2
  EXPECT_NEAR(primitiveSignedDistance(plane, {5, -3, 2.5}), 0.5, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(plane, {0, 0, 1}), -1.0, 1e-12);
  expectNear(primitiveNormalAt(plane, {1, 2, 3}), Vector3d::UnitZ());
}

TEST(PrimitiveGeometry, SphereAndCylinderMeasureRadially) {
  const Primitive sphere = make(PrimitiveType::Sphere, {1, 1, 1, 2});
  EXPECT_NEAR(primitiveSignedDistance(sphere, {1, 1, 4}), 1.0, 1e-12);
  expectNear(primitiveNormalAt(sphere, {1, -5, 1}), -Vector3d::UnitY());
  // Axis through (0, 0, 5) along x, radius 1: the x coordinate does not matter.
  const Primitive cylinder = make(PrimitiveType::Cylinder, {0, 0, 5, 1, 0, 0, 1});
  EXPECT_NEAR(primitiveSignedDistance(cylinder, {100, 0, 5.25}), -0.75, 1e-12);
  expectNear(primitiveNormalAt(cylinder, {-7, 3, 5}), Vector3d::UnitY());
}

TEST(PrimitiveGeometry, ConeDistanceIsToItsGeneratorLine) {
  // Apex at the origin opening along +z with a 45 degree half angle: the surface is z = sqrt(x^2 + y^2).
  const Primitive cone = make(PrimitiveType::Cone, {0, 0, 0, 0, 0, 1, std::numbers::pi / 4});
  EXPECT_NEAR(primitiveSignedDistance(cone, {1, 0, 1}), 0.0, 1e-12);
  // (2, 0, 0) lies outside; its nearest surface point is (1, 0, 1), at sqrt(2).
  EXPECT_NEAR(primitiveSignedDistance(cone, {2, 0, 0}), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(cone, {0, 0, 2}), -std::sqrt(2.0), 1e-12);  // on the axis, inside
  // Behind the apex the nearest point is the apex itself.
  EXPECT_NEAR(primitiveSignedDistance(cone, {0, 0, -3}), 3.0, 1e-12);
  expectNear(primitiveNormalAt(cone, {1, 0, 1}), Vector3d(1, 0, -1).normalized());
}

TEST(PrimitiveGeometry, TorusDistanceIsToItsTube) {
  // Centre (0, 0, 1), axis z, minor radius 0.5, major radius 2 (GLF order: minor then major).
  const Primitive torus = make(PrimitiveType::Torus, {0, 0, 1, 0, 0, 1, 0.5, 2});
  EXPECT_NEAR(primitiveSignedDistance(torus, {2.5, 0, 1}), 0.0, 1e-12);
  EXPECT_NEAR(primitiveSignedDistance(torus, {0, 2, 1}), -0.5, 1e-12);  // the tube's core
  EXPECT_NEAR(primitiveSignedDistance(torus, {0, 0, 1}), 1.5, 1e-12);   // the hole's centre
  expectNear(primitiveNormalAt(torus, {0, -2, 1.5}), Vector3d::UnitZ());
  expectNear(primitiveNormalAt(torus, {1.2, 0, 1}), -Vector3d::UnitX());
}

}  // namespace
}  // namespace pcan::core
