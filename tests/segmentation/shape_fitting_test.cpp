#include "segmentation/shape_fitting.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "../selection/simulated_room.h"
#include "segmentation/result_groups.h"

namespace pcan::segmentation {
namespace {

const selection::test::SimulatedRoom& room() {
  static const selection::test::SimulatedRoom r(3, 500, 1000, true);
  return r;
}

Eigen::Vector3d globalAt(std::uint32_t i) {
  const auto& c = room().dataset.cloud;
  return c.origin + Eigen::Vector3d(c.positions[i].x, c.positions[i].y, c.positions[i].z);
}

// A rough user selection of one surface: its points, and as many again times 3/7 of the other
// points nearest to it (so 30 % of the selection is clutter from the neighbours).
std::vector<std::uint32_t> roughSelection(std::uint32_t instance) {
  const auto& r = room();
  std::vector<std::uint32_t> mine, others;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::uint32_t i = 0; i < r.instanceOfPoint.size(); ++i) {
    if (r.instanceOfPoint[i] == instance) {
      mine.push_back(i);
      centre += globalAt(i);
    }
  }
  centre /= static_cast<double>(mine.size());
  for (std::uint32_t i = 0; i < r.instanceOfPoint.size(); ++i) {
    if (r.instanceOfPoint[i] != instance && (globalAt(i) - centre).norm() < 1.0) others.push_back(i);
  }
  const std::size_t clutter = mine.size() * 3 / 7;
  std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(std::min(clutter, others.size())),
                    others.end(), [&](std::uint32_t a, std::uint32_t b) {
                      return (globalAt(a) - centre).norm() < (globalAt(b) - centre).norm();
                    });
  others.resize(std::min(clutter, others.size()));
  mine.insert(mine.end(), others.begin(), others.end());
  return mine;
}

double axisSine(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.normalized().cross(b.normalized()).norm(); }

struct Case {
  std::string object;
  core::PrimitiveType type;
};

// Issue 6: on the simulated room's sphere, cylinders, cone and tori, each selected with 30 %
// clutter, the right type is recommended and its parameters are within 2 % of the truth.
TEST(ShapeFitting, RecommendsTheRightTypeWithParametersWithinTwoPercent) {
  const auto& r = room();
  int tested = 0;
  for (const auto& surface : r.scene.surfaces()) {
    std::optional<core::PrimitiveType> type;
    if (std::holds_alternative<simulation::SphereSurface>(surface.shape)) type = core::PrimitiveType::Sphere;
    if (std::holds_alternative<simulation::CylinderSurface>(surface.shape)) type = core::PrimitiveType::Cylinder;
    if (std::holds_alternative<simulation::ConeSurface>(surface.shape)) type = core::PrimitiveType::Cone;
    if (std::holds_alternative<simulation::TorusSurface>(surface.shape)) type = core::PrimitiveType::Torus;
    if (!type || surface.className == "table" || surface.className == "chair") continue;  // legs: too thin here
    if (const auto* c = std::get_if<simulation::CylinderSurface>(&surface.shape); c && c->radius < 0.02) continue;  // the lamp's cord
    const std::vector<std::uint32_t> selection = roughSelection(surface.instanceId);
    if (selection.size() < 300) continue;
    auto report = fitShapes(r.dataset.cloud, selection);
    ASSERT_TRUE(report.ok()) << report.error().describe();
    const FitReport& f = report.value();
    std::printf("%-8s %6zu selected, noise %.4f eps %.4f: ", surface.objectName.c_str(), selection.size(), f.noiseM,
                f.epsilonM);
    for (const ShapeFit& s : f.fits) {
      std::printf("%s %.2f/%.2e  ", std::string(core::primitiveTypeName(s.type)).c_str(), s.coverage,
                  s.meanSquaredErrorM2);
    }
    std::printf("\n");
    ++tested;
    ASSERT_TRUE(f.recommended) << surface.objectName;
    EXPECT_EQ(*f.recommended, *type) << surface.objectName;
    const ShapeFit* fit = f.fit(*type);
    ASSERT_TRUE(fit && fit->found) << surface.objectName;
    const auto& q = fit->primitive.parameters;
    const Eigen::Vector3d at(q[0], q[1], q[2]), axis(q[3], q[4], q[5]);
    if (const auto* s = std::get_if<simulation::SphereSurface>(&surface.shape)) {
      EXPECT_NEAR(q[3], s->radius, 0.02 * s->radius) << surface.objectName;
      EXPECT_LE((at - s->centre).norm(), 0.02 * s->radius) << surface.objectName;
    }
    if (const auto* c = std::get_if<simulation::CylinderSurface>(&surface.shape)) {
      EXPECT_NEAR(q[6], c->radius, 0.02 * c->radius) << surface.objectName;
      EXPECT_LE(axisSine(axis, c->axis), 0.02) << surface.objectName;
      const Eigen::Vector3d off = (at - c->base) - (at - c->base).dot(c->axis) * c->axis;  // from the true axis
      EXPECT_LE(off.norm(), 0.02 * c->radius) << surface.objectName;
    }
    if (const auto* c = std::get_if<simulation::ConeSurface>(&surface.shape)) {
      EXPECT_NEAR(q[6], c->halfAngle, 0.02 * c->halfAngle) << surface.objectName;
      EXPECT_LE(axisSine(axis, c->axis), 0.02) << surface.objectName;
      EXPECT_LE((at - c->apex).norm(), 0.02 * c->farS) << surface.objectName;
    }
    if (const auto* t = std::get_if<simulation::TorusSurface>(&surface.shape)) {
      EXPECT_NEAR(q[7], t->majorRadius, 0.02 * t->majorRadius) << surface.objectName;
      EXPECT_NEAR(q[6], t->minorRadius, 0.02 * t->minorRadius) << surface.objectName;
      EXPECT_LE(axisSine(axis, t->axis), 0.02) << surface.objectName;
      EXPECT_LE((at - t->centre).norm(), 0.02 * t->majorRadius) << surface.objectName;
    }
  }
  EXPECT_EQ(tested, 6);  // the ball, the column, the pipe, the lamp shade and both rings
}

// Accepting a fit: a group of its inliers with the primitive; the group it was fitted on keeps
// the outliers; one undo step puts everything back.
TEST(ShapeFitting, AcceptingAFitMakesAGroupOfItsInliers) {
  const auto& r = room();
  std::uint32_t ball = 0;
  for (const auto& surface : r.scene.surfaces()) {
    if (surface.objectName == "ball 1") ball = surface.instanceId;
  }
  const std::vector<std::uint32_t> selection = roughSelection(ball);
  auto report = fitShapes(r.dataset.cloud, selection);
  ASSERT_TRUE(report.ok());
  annotation::Annotation a(r.dataset.cloud.pointCount(), {});
  const std::uint32_t rough = a.createGroup().value();
  ASSERT_TRUE(a.add(rough, selection).ok());
  const auto id = acceptFit(a, report.value(), core::PrimitiveType::Sphere);
  ASSERT_TRUE(id.ok()) << id.error().describe();
  const annotation::Group* g = a.group(id.value());
  EXPECT_EQ(g->attributes.name, "Sphere_1");
  ASSERT_TRUE(g->attributes.primitive);
  EXPECT_EQ(g->attributes.primitive->type, core::PrimitiveType::Sphere);
  EXPECT_EQ(a.pointsOf(id.value()), report.value().fit(core::PrimitiveType::Sphere)->inliers);
  EXPECT_EQ(a.group(rough)->pointCount, selection.size() - g->pointCount);
  ASSERT_TRUE(a.undo().ok());
  EXPECT_EQ(a.group(rough)->pointCount, selection.size());
  FitReport none;
  none.fits.push_back({});
  EXPECT_FALSE(acceptFit(a, none, core::PrimitiveType::Plane).ok());
}

}  // namespace
}  // namespace pcan::segmentation
