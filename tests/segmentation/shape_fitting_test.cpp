#include "segmentation/shape_fitting.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "../selection/simulated_room.h"
#include "core/primitive_geometry.h"
#include "segmentation/result_groups.h"
#include "support/test_support.h"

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

// The room of simulator seed `seed` scanned three times at 300 x 600, where ring 2 holds 100
// points, the table legs 50 to 250 and the chair legs 10 to 70, as in issue 12's reports (97
// points on ring 2 of seed 1; seed 7's table leg 16 and chair leg 31 called planes).
const selection::test::SimulatedRoom& smallRoom(std::uint64_t seed) {
  static std::map<std::uint64_t, std::unique_ptr<selection::test::SimulatedRoom>> rooms;
  auto& r = rooms[seed];
  if (!r) r = std::make_unique<selection::test::SimulatedRoom>(3, 300, 600, true, seed);
  return *r;
}

Eigen::Vector3d globalOf(const core::PointCloud& c, std::uint32_t i) {
  return c.origin + Eigen::Vector3d(c.positions[i].x, c.positions[i].y, c.positions[i].z);
}

core::PrimitiveType trueType(const simulation::SurfaceShape& shape) {
  if (std::holds_alternative<simulation::SphereSurface>(shape)) return core::PrimitiveType::Sphere;
  if (std::holds_alternative<simulation::CylinderSurface>(shape)) return core::PrimitiveType::Cylinder;
  if (std::holds_alternative<simulation::ConeSurface>(shape)) return core::PrimitiveType::Cone;
  if (std::holds_alternative<simulation::TorusSurface>(shape)) return core::PrimitiveType::Torus;
  return core::PrimitiveType::Plane;
}

// The selection's width in point spacings, by brute force from its points alone (fitShapes'
// rule, shape_fitting.h): the width of an even strip with the points' variance across their
// longest direction, sqrt(12 x the middle eigenvalue of their scatter), over the median distance
// from a point to its nearest other.
double spacingsAcross(const core::PointCloud& c, const std::vector<std::uint32_t>& ids) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : ids) mean += globalOf(c, i) / static_cast<double>(ids.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : ids) {
    const Eigen::Vector3d d = globalOf(c, i) - mean;
    scatter += d * d.transpose() / static_cast<double>(ids.size());
  }
  const double middle = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues()[1];
  const double across = std::sqrt(12 * std::max(0.0, middle));
  std::vector<double> nearest;
  for (std::uint32_t i : ids) {
    double d = std::numeric_limits<double>::infinity();
    for (std::uint32_t j : ids) d = i == j ? d : std::min(d, (globalOf(c, i) - globalOf(c, j)).norm());
    nearest.push_back(d);
  }
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
  return across / nearest[nearest.size() / 2];
}

// The fitted parameters against the truth: within 2 % or the scanner's noise, whichever is larger
// (axes within 3 degrees, a cone's angle within 2 degrees).
void expectNearTruth(const core::Primitive& fit, const simulation::SurfaceShape& shape, const Eigen::Vector3d& centroid,
                     double noiseM, const std::string& name) {
  const auto& q = fit.parameters;
  const Eigen::Vector3d at(q[0], q[1], q[2]), axis(q[3], q[4], q[5]);
  const double sine = std::sin(3.0 * std::numbers::pi / 180);
  const auto tolerance = [&](double size) { return std::max(0.02 * size, noiseM); };
  if (const auto* p = std::get_if<simulation::PlanarPatch>(&shape)) {
    const Eigen::Vector3d n = p->u.cross(p->v).normalized();
    EXPECT_LE(axisSine(at, n), sine) << name;
    const Eigen::Vector3d foot = centroid - (at.dot(centroid) + q[3]) * at;  // on the fitted plane
    EXPECT_LE(std::abs(n.dot(foot - p->origin)), noiseM) << name;
  }
  if (const auto* s = std::get_if<simulation::SphereSurface>(&shape)) {
    EXPECT_NEAR(q[3], s->radius, tolerance(s->radius)) << name;
    EXPECT_LE((at - s->centre).norm(), tolerance(s->radius)) << name;
  }
  if (const auto* c = std::get_if<simulation::CylinderSurface>(&shape)) {
    EXPECT_NEAR(q[6], c->radius, tolerance(c->radius)) << name;
    EXPECT_LE(axisSine(axis, c->axis), sine) << name;
    const Eigen::Vector3d off = (at - c->base) - (at - c->base).dot(c->axis) * c->axis;
    EXPECT_LE(off.norm(), tolerance(c->radius)) << name;
  }
  if (const auto* c = std::get_if<simulation::ConeSurface>(&shape)) {
    EXPECT_NEAR(q[6], c->halfAngle, 2.0 * std::numbers::pi / 180) << name;
    EXPECT_LE(axisSine(axis, c->axis), sine) << name;
    EXPECT_LE((at - c->apex).norm(), tolerance(c->farS)) << name;
  }
  if (const auto* t = std::get_if<simulation::TorusSurface>(&shape)) {
    EXPECT_NEAR(q[7], t->majorRadius, tolerance(t->majorRadius)) << name;
    EXPECT_NEAR(q[6], t->minorRadius, tolerance(t->minorRadius)) << name;
    EXPECT_LE(axisSine(axis, t->axis), sine) << name;
    EXPECT_LE((at - t->centre).norm(), tolerance(t->majorRadius)) << name;
  }
}

// Issue 12: every surface of three rooms, large and small, each selected exactly (an even subset
// of at most 1 500 of its points), is recommended as its true type with its parameters near the
// truth, or, only where its points are too thin to tell (under 20, or under 2.5 point spacings
// across, measured here by brute force; a margin of 5 % either side of 2.5 goes both ways), not
// recommended, with the reason. Never a wrong type. Before: ring 2 was a cone (local plane fits
// put its noise at 16 mm); table legs 6 cm thick were planes, toruses, cones or cylinders of half
// their radius, chair legs planes, because every RANSAC cylinder came from normals 30 to 60
// degrees off.
TEST(ShapeFitting, RecommendsEveryPrimitiveOfTheRoomAsItsTrueType) {
  PCAN_RELEASE_ONLY_AT_ROOM_SCALE();
  constexpr double kNoiseM = 0.003;  // the simulator's range noise
  int tested = 0, curved = 0, tableLegs = 0, chairLegs = 0, tooThin = 0;
  for (const std::uint64_t seed : {1, 7, 3}) {
    const auto& r = smallRoom(seed);
    const core::PointCloud& cloud = r.dataset.cloud;
    std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
    for (std::uint32_t i = 0; i < r.instanceOfPoint.size(); ++i) pointsOf[r.instanceOfPoint[i]].push_back(i);
    for (const auto& surface : r.scene.surfaces()) {
      const std::vector<std::uint32_t>& all = pointsOf[surface.instanceId];
      const core::PrimitiveType type = trueType(surface.shape);
      const std::string name = "seed " + std::to_string(seed) + " " + std::to_string(surface.instanceId) + " " +
                               surface.objectName + " " + std::string(core::primitiveTypeName(type));
      if (all.size() < 10) continue;  // fitShapes refuses
      std::vector<std::uint32_t> selection;
      const std::size_t step = (all.size() + 1499) / 1500;
      for (std::size_t k = 0; k < all.size(); k += step) selection.push_back(all[k]);
      auto report = fitShapes(cloud, selection);
      ASSERT_TRUE(report.ok()) << report.error().describe();
      const FitReport& f = report.value();
      const double across = spacingsAcross(cloud, selection);
      std::printf("%-30s %6zu points, %5.1f spacings across, noise %.4f: ", name.c_str(), selection.size(),
                  std::min(across, 999.0), f.noiseM);
      for (const ShapeFit& s : f.fits) {
        std::printf("%c %.2f/%.1f ", core::primitiveTypeName(s.type)[0], s.coverage,
                    1000 * std::sqrt(s.meanSquaredErrorM2));
      }
      std::printf("-> %s\n", f.recommended ? std::string(core::primitiveTypeName(*f.recommended)).c_str()
                                           : f.whyNoRecommendation.value_or("none").c_str());
      if (f.recommended) {
        EXPECT_EQ(*f.recommended, type) << name;  // never a wrong type
      }
      const bool thin = selection.size() < 20 || across < 2.5 * 0.95;
      const bool wide = selection.size() >= 20 && across > 2.5 * 1.05;
      if (!f.recommended) {
        EXPECT_TRUE(f.whyNoRecommendation) << name;
        EXPECT_FALSE(wide) << name << ": " << across << " point spacings across";
        ++tooThin;
        continue;
      }
      EXPECT_FALSE(thin) << name << ": recommended at " << across << " point spacings across";
      ++tested;
      curved += type != core::PrimitiveType::Plane;
      tableLegs += surface.className == "table" && type == core::PrimitiveType::Cylinder;
      chairLegs += surface.className == "chair" && type == core::PrimitiveType::Cylinder;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (std::uint32_t i : selection) centroid += globalOf(cloud, i) / static_cast<double>(selection.size());
      if (const ShapeFit* fit = f.fit(type); fit && fit->found) {
        expectNearTruth(fit->primitive, surface.shape, centroid, kNoiseM, name);
      }
    }
  }
  std::printf("%d recommended (%d curved: %d table legs, %d chair legs), %d too thin\n", tested, curved, tableLegs,
              chairLegs, tooThin);
  EXPECT_GE(tableLegs, 9);     // of 12; the other 3 are 2 point spacings across
  EXPECT_GE(chairLegs, 6);     // of 36; the others are one or two columns of points, or under 20
  EXPECT_GE(curved, 18 + 15);  // the ball, column, pipe, lamp shade and both rings of each room, and the legs
  EXPECT_GE(tested, 120);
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
