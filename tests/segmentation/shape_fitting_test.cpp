#include "segmentation/shape_fitting.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>

#include "../selection/simulated_room.h"
#include "core/primitive_geometry.h"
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

// The room scanned three times at 300 x 600, where ring 2 holds 100 points and the chair legs
// 60 to 400, as in issue 12's report (97 points on ring 2).
const selection::test::SimulatedRoom& smallRoom() {
  static const selection::test::SimulatedRoom r(3, 300, 600, true);
  return r;
}

Eigen::Vector3d globalOf(std::uint32_t i) {
  const auto& c = smallRoom().dataset.cloud;
  return c.origin + Eigen::Vector3d(c.positions[i].x, c.positions[i].y, c.positions[i].z);
}

core::PrimitiveType trueType(const simulation::SurfaceShape& shape) {
  if (std::holds_alternative<simulation::SphereSurface>(shape)) return core::PrimitiveType::Sphere;
  if (std::holds_alternative<simulation::CylinderSurface>(shape)) return core::PrimitiveType::Cylinder;
  if (std::holds_alternative<simulation::ConeSurface>(shape)) return core::PrimitiveType::Cone;
  if (std::holds_alternative<simulation::TorusSurface>(shape)) return core::PrimitiveType::Torus;
  return core::PrimitiveType::Plane;
}

// Whether the points can show their surface's type, judged against the truth: not when they lie
// on a line (one scan column down a board's edge) or span fewer than 4 point spacings across (a
// chair leg 3 cm thick seen from 3 m, two points wide); not for a curved surface whose true shape
// under them (each point moved onto it) is within 2 noise widths of a plane (a sliver of its
// arc); nor for a curved part under 10 cm across whose estimated normals are off by more than
// 30 degrees (median), since RANSAC draws its shapes from those normals (normal estimation's
// limit, not the fit's). What is left of the room is tested.
std::optional<std::string> whyUntestable(const std::vector<std::uint32_t>& ids, const simulation::SurfaceShape& shape,
                                         double noiseM) {
  const core::Primitive truth = simulation::primitiveOf(shape);
  const auto spread = [&](bool ontoTruth) {  // eigenvalues of the points' scatter, ascending
    std::vector<Eigen::Vector3d> points;
    for (std::uint32_t i : ids) {
      const Eigen::Vector3d p = globalOf(i);
      points.push_back(ontoTruth ? Eigen::Vector3d(p - core::primitiveSignedDistance(truth, p) * core::primitiveNormalAt(truth, p)) : p);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : points) mean += p / static_cast<double>(points.size());
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (const auto& p : points) c += (p - mean) * (p - mean).transpose() / static_cast<double>(points.size());
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().cwiseMax(0.0).eval();
  };
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double across = std::sqrt(12 * spread(false)[1]);  // the width of an even strip
  if (across < 0.02) return "its points lie on a line";
  if (ids.size() < 5000) {
    std::vector<double> nearest;  // by brute force
    for (std::uint32_t i : ids) {
      double d = std::numeric_limits<double>::infinity();
      for (std::uint32_t j : ids) d = i == j ? d : std::min(d, (globalOf(i) - globalOf(j)).norm());
      nearest.push_back(d);
    }
    if (across < 4 * median(nearest)) return "fewer than 4 point spacings across";
  }
  if (truth.type == core::PrimitiveType::Plane) return std::nullopt;
  if (std::sqrt(spread(true)[0]) < 2 * noiseM) return "its true surface there is within 2 noise widths of a plane";
  std::vector<double> off;
  for (std::uint32_t i : ids) {
    const core::Vec3f& n = smallRoom().dataset.cloud.normals[i];
    const double c = std::abs(core::primitiveNormalAt(truth, globalOf(i)).dot(Eigen::Vector3d(n.x, n.y, n.z)));
    off.push_back(std::acos(std::min(1.0, c)) * 180 / std::numbers::pi);
  }
  if (across < 0.1 && median(off) > 30) return "its estimated normals are off by " + std::to_string(median(off)) + " degrees";
  return std::nullopt;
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

// Issue 12: every primitive surface of the room, large and small (an exact selection of its
// points, an even subset of at most 20 000 of them), is recommended as its true type with its
// parameters near the truth. At this size ring 2 holds 100 points: its local plane fits put the
// noise at 16 mm (true 3 mm along the ray), and it was recommended as a cone, table and chair
// legs as planes.
TEST(ShapeFitting, RecommendsEveryPrimitiveOfTheRoomAsItsTrueType) {
  const auto& r = smallRoom();
  constexpr double kNoiseM = 0.003;  // the simulator's range noise
  std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
  for (std::uint32_t i = 0; i < r.instanceOfPoint.size(); ++i) pointsOf[r.instanceOfPoint[i]].push_back(i);
  int tested = 0, curved = 0;
  bool ringTwoTested = false;
  for (const auto& surface : r.scene.surfaces()) {
    const std::vector<std::uint32_t>& all = pointsOf[surface.instanceId];
    const core::PrimitiveType type = trueType(surface.shape);
    const std::string name = std::to_string(surface.instanceId) + " " + surface.objectName + " " +
                             std::string(core::primitiveTypeName(type));
    if (all.size() < 50) continue;
    if (const auto why = whyUntestable(all, surface.shape, kNoiseM)) {
      std::printf("%-22s %6zu points: not tested, %s\n", name.c_str(), all.size(), why->c_str());
      continue;
    }
    std::vector<std::uint32_t> selection;
    const std::size_t step = (all.size() + 19999) / 20000;
    for (std::size_t k = 0; k < all.size(); k += step) selection.push_back(all[k]);
    auto report = fitShapes(r.dataset.cloud, selection);
    ASSERT_TRUE(report.ok()) << report.error().describe();
    const FitReport& f = report.value();
    std::printf("%-22s %6zu points, noise %.4f: ", name.c_str(), selection.size(), f.noiseM);
    for (const ShapeFit& s : f.fits) {
      std::printf("%c %.2f/%.1f ", core::primitiveTypeName(s.type)[0], s.coverage, 1000 * std::sqrt(s.meanSquaredErrorM2));
    }
    std::printf("-> %s\n", f.recommended ? std::string(core::primitiveTypeName(*f.recommended)).c_str() : "none");
    ++tested;
    curved += type != core::PrimitiveType::Plane;
    ringTwoTested = ringTwoTested || surface.objectName == "ring 2";
    EXPECT_TRUE(f.recommended && *f.recommended == type) << name;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::uint32_t i : selection) centroid += globalOf(i) / static_cast<double>(selection.size());
    if (const ShapeFit* fit = f.fit(type); fit && fit->found) {
      expectNearTruth(fit->primitive, surface.shape, centroid, kNoiseM, name);
    }
  }
  EXPECT_GE(curved, 7);  // the ball, the column, the pipe, the lamp shade, both rings, a table leg
  EXPECT_GE(tested, 30);
  EXPECT_TRUE(ringTwoTested);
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
