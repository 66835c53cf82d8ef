#include "selection/screen_selection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace pcan::selection {
namespace {

// A scene with occlusion, far from the global origin: a wall, a box-shaped cluster in front of it,
// and scattered points.
core::PointCloud makeScene(std::uint32_t seed) {
  core::PointCloud c;
  c.origin = {5000.0, 2000.0, 100.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) c.positions.push_back({8.0f * u(rng) - 4.0f, 6.0f, 3.0f * u(rng)});  // wall y = 6
  for (int i = 0; i < 4000; ++i) c.positions.push_back({u(rng) - 0.5f, 3.0f + u(rng), 1.0f + u(rng)});
  for (int i = 0; i < 3000; ++i) c.positions.push_back({10 * u(rng) - 5, 10 * u(rng) - 2, 4 * u(rng)});
  return c;
}

Camera sceneCamera(const core::PointCloud& c) {
  return Camera::lookingAt(c.origin + Eigen::Vector3d(0, -2, 1.5), c.origin + Eigen::Vector3d(0, 6, 1.5), 60, 320, 240);
}

// Brute force, as OpenGL draws points: every point projected, each covering the n x n pixels whose
// centres lie within n / 2 of it (n the point size), each pixel's front depth the nearest covering
// it (rounded to float, as the index keeps it); a point is visible when it is within the
// tolerance of the front at one of its pixels.
struct Reference {
  std::vector<std::optional<ScreenPoint>> at;
  std::vector<float> front;
  int width, height, n;
  Reference(const Camera& camera, const core::PointCloud& cloud, double pointSize)
      : front(static_cast<std::size_t>(camera.width * camera.height), std::numeric_limits<float>::infinity()),
        width(camera.width),
        height(camera.height),
        n(std::max(1, static_cast<int>(std::lround(pointSize)))) {
    const Projector projector(camera, cloud);
    for (const auto& p : cloud.positions) at.push_back(projector.project(p));
    for (const auto& s : at) {
      if (s) forEachCovered(*s, [&](std::size_t pixel) { front[pixel] = std::min(front[pixel], static_cast<float>(s->depth)); });
    }
  }
  // Pixel (x, y) is covered when its centre is in [p - n/2, p + n/2) on both axes.
  template <typename Visit>
  void forEachCovered(const ScreenPoint& s, const Visit& visit) const {
    for (int y = static_cast<int>(std::floor(s.y)) - n; y <= static_cast<int>(std::floor(s.y)) + n; ++y) {
      for (int x = static_cast<int>(std::floor(s.x)) - n; x <= static_cast<int>(std::floor(s.x)) + n; ++x) {
        if (x < 0 || y < 0 || x >= width || y >= height) continue;
        if (x + 0.5 < s.x - n / 2.0 || x + 0.5 >= s.x + n / 2.0 || y + 0.5 < s.y - n / 2.0 || y + 0.5 >= s.y + n / 2.0) {
          continue;
        }
        visit(static_cast<std::size_t>(y * width + x));
      }
    }
  }
  template <typename Inside>
  std::vector<std::uint32_t> select(const ScreenOptions& o, const Inside& inside, int /*height*/) const {
    std::vector<std::uint32_t> ids;
    for (std::uint32_t i = 0; i < at.size(); ++i) {
      if (!at[i]) continue;
      const int px = static_cast<int>(std::floor(at[i]->x)), py = static_cast<int>(std::floor(at[i]->y));
      if (px < 0 || py < 0 || px >= width || py >= height || !inside(*at[i])) continue;
      if (o.depthRange && (at[i]->depth < o.depthRange->first || at[i]->depth > o.depthRange->second)) continue;
      if (o.visibleOnly) {
        bool shows = false;
        forEachCovered(*at[i], [&](std::size_t pixel) { shows |= at[i]->depth <= static_cast<double>(front[pixel]) + o.depthToleranceM; });
        if (!shows) continue;
      }
      ids.push_back(i);
    }
    return ids;
  }
};

TEST(ScreenSelection, ProjectorMatchesAWorkedExample) {
  core::PointCloud c;
  c.origin = {100, 200, 300};
  // At the origin of the cloud, looking along +y with a 90 degree vertical field of view.
  const Camera cam = Camera::lookingAt(c.origin, c.origin + Eigen::Vector3d(0, 1, 0), 90, 200, 100);
  const Projector p(cam, c);
  const auto centre = p.project({0, 5, 0});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x, 100, 1e-9);
  EXPECT_NEAR(centre->y, 50, 1e-9);
  EXPECT_NEAR(centre->depth, 5, 1e-9);
  const auto top = p.project({0, 5, 5});  // 45 degrees up: the top edge
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->y, 0, 1e-6);
  EXPECT_FALSE(p.project({0, -5, 0}));  // behind
}

// A sphere's centre dragged on screen stays under the cursor at the same depth; pushed along the
// view it moves straight away from the camera.
TEST(ScreenSelection, UnprojectIsTheInverseOfProjecting) {
  core::PointCloud c;
  c.origin = {100, 200, 300};
  const Camera cam = Camera::lookingAt(c.origin + Eigen::Vector3d(1, -3, 2), c.origin + Eigen::Vector3d(0, 2, 1), 55, 320, 240);
  const Projector p(cam, c);
  for (const core::Vec3f local : {core::Vec3f{0, 0, 0}, core::Vec3f{0.5f, 3, 1.5f}, core::Vec3f{-2, 6, 0.2f}}) {
    const auto s = p.project(local);
    ASSERT_TRUE(s);
    const Eigen::Vector3d back = unproject(cam, s->x, s->y, s->depth);
    EXPECT_NEAR((back - (c.origin + Eigen::Vector3d(local.x, local.y, local.z))).norm(), 0, 1e-6);
  }
}

TEST(ScreenSelection, SphereCentreFollowsTheCursorAndTheViewAxis) {
  core::PointCloud c;  // origin 0: local = global for the projector
  const Camera cam = sceneCamera(c);
  const Projector p(cam, c);
  const Eigen::Vector3d start(0.7, 4.0, 1.2);
  const auto at = [&](const Eigen::Vector3d& g) {
    return p.project({static_cast<float>(g.x()), static_cast<float>(g.y()), static_cast<float>(g.z())}).value();
  };
  const ScreenPoint before = at(start);
  const Eigen::Vector3d dragged = moveInViewPlane(cam, start, 25, -12);
  const ScreenPoint after = at(dragged);
  EXPECT_NEAR(after.x, before.x + 25, 1e-3);
  EXPECT_NEAR(after.y, before.y - 12, 1e-3);
  EXPECT_NEAR(after.depth, before.depth, 1e-5);
  const Eigen::Vector3d pushed = moveAlongView(cam, start, 2.0);
  EXPECT_NEAR(at(pushed).depth, before.depth + 2.0, 1e-5);
  EXPECT_NEAR((pushed - start).norm(), 2.0, 1e-12);
  EXPECT_EQ(moveInViewPlane(cam, Eigen::Vector3d(0, -10, 1.5), 5, 5), Eigen::Vector3d(0, -10, 1.5));  // behind
}

TEST(ScreenSelection, RectangleMatchesBruteForceVisibleAndThrough) {
  const core::PointCloud c = makeScene(1);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  for (double size : {1.0, 2.0, 3.0, 4.0}) {
    const Reference ref(cam, c, size);
    for (bool visible : {true, false}) {
      ScreenOptions o;
      o.visibleOnly = visible;
      o.pointSizePx = size;
      auto r = selectRectangle(cam, c, tree, 140.5, 60.25, 100, 200, o);
      ASSERT_TRUE(r.ok());
      const auto expected = ref.select(
          o, [](const ScreenPoint& p) {
            // The pixel's centre inside the rectangle.
            const double x = std::floor(p.x) + 0.5, y = std::floor(p.y) + 0.5;
            return x >= 100 && x <= 140.5 && y >= 60.25 && y <= 200;
          }, cam.height);
      EXPECT_EQ(r.value().ids, expected) << "size " << size << " visible " << visible;
      EXPECT_GT(expected.size(), 100u);
    }
  }
  // Seen from the front, the cluster hides part of the wall: visible-only selects fewer.
  ScreenOptions through;
  through.visibleOnly = false;
  const auto all = selectRectangle(cam, c, tree, 0, 0, 320, 240, through);
  const auto front = selectRectangle(cam, c, tree, 0, 0, 320, 240);
  ASSERT_TRUE(all.ok() && front.ok());
  EXPECT_LT(front.value().ids.size(), all.value().ids.size());
  // Every point in view, over 16 384 of them: the through path's parts joined in id order.
  const auto everything = Reference(cam, c, 3).select(through, [](const ScreenPoint&) { return true; }, cam.height);
  EXPECT_GT(everything.size(), 16384u);
  EXPECT_EQ(all.value().ids, everything);
  // The thesis's near and far planes: the depths of the points inside; one metre deep around a
  // single point.
  EXPECT_GT(all.value().nearestDepth, 0);
  EXPECT_LE(all.value().farthestDepth, 100);
  EXPECT_EQ(frustumDepths(all.value()), (std::pair{all.value().nearestDepth, all.value().farthestDepth}));
  ScreenSelection one;
  one.ids = {7};
  one.nearestDepth = one.farthestDepth = 4.5;
  EXPECT_EQ(frustumDepths(one), (std::pair{4.5, 5.5}));
  EXPECT_FALSE(frustumDepths(ScreenSelection{}));
}

TEST(ScreenSelection, DepthRangeNarrowsTheFrustum) {
  const core::PointCloud c = makeScene(2);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  ScreenOptions o;
  o.visibleOnly = false;
  o.depthRange = std::pair{4.5, 5.5};  // the cluster lies 5 to 6 m away, the wall 8 m
  auto r = selectRectangle(cam, c, tree, 0, 0, 320, 240, o);
  ASSERT_TRUE(r.ok());
  const Reference ref(cam, c, 3);
  EXPECT_EQ(r.value().ids, ref.select(
                               o, [](const ScreenPoint&) { return true; }, cam.height));
  EXPECT_GE(r.value().nearestDepth, 4.5);
  EXPECT_LE(r.value().farthestDepth, 5.5);
}

TEST(ScreenSelection, LassoMatchesBruteForceEvenWhenItCrossesItself) {
  const core::PointCloud c = makeScene(3);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  const Reference ref(cam, c, 3);
  // A bow tie (its two edges cross in the middle) and a concave star.
  const std::vector<std::vector<Eigen::Vector2d>> polygons{{{40, 30}, {280, 210}, {280, 30}, {40, 210}},
                                                           {{160, 10},
                                                            {190, 100},
                                                            {300, 110},
                                                            {200, 150},
                                                            {240, 230},
                                                            {160, 170},
                                                            {80, 230},
                                                            {120, 150},
                                                            {20, 110},
                                                            {130, 100}}};
  for (const auto& polygon : polygons) {
    for (bool visible : {true, false}) {
      ScreenOptions o;
      o.visibleOnly = visible;
      auto r = selectLasso(cam, c, tree, polygon, o);
      ASSERT_TRUE(r.ok());
      const auto expected = ref.select(
          o,
          [&](const ScreenPoint& p) {
            // Even-odd at the pixel centre, written independently of the rasteriser.
            const double x = std::floor(p.x) + 0.5, y = std::floor(p.y) + 0.5;
            int crossings = 0;
            for (std::size_t i = 0; i < polygon.size(); ++i) {
              const auto& a = polygon[i];
              const auto& b = polygon[(i + 1) % polygon.size()];
              if ((a.y() > y) == (b.y() > y)) continue;
              const double t = (y - a.y()) / (b.y() - a.y());
              if (a.x() + t * (b.x() - a.x()) > x) ++crossings;
            }
            return crossings % 2 == 1;
          },
          cam.height);
      EXPECT_EQ(r.value().ids, expected) << polygon.size() << " vertices, visible " << visible;
      EXPECT_GT(expected.size(), 100u);
    }
  }
}

TEST(ScreenSelection, BrushMatchesBruteForce) {
  const core::PointCloud c = makeScene(6);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  const Reference ref(cam, c, 3);
  const std::vector<std::vector<Eigen::Vector2d>> paths{{{20, 40}, {120, 60}, {200, 200}, {300, 190}}, {{160, 120}}};
  for (const auto& path : paths) {
    for (bool visible : {true, false}) {
      ScreenOptions o;
      o.visibleOnly = visible;
      auto r = selectBrush(cam, c, tree, path, 12.5, o);
      ASSERT_TRUE(r.ok());
      const auto expected = ref.select(
          o,
          [&](const ScreenPoint& p) {
            const Eigen::Vector2d centre(std::floor(p.x) + 0.5, std::floor(p.y) + 0.5);
            for (std::size_t i = 0; i < path.size(); ++i) {
              const Eigen::Vector2d a = path[i], b = path[std::min(i + 1, path.size() - 1)];
              // Distance to segment ab: to its ends, and to the foot of the perpendicular.
              double best = std::min((centre - a).norm(), (centre - b).norm());
              const Eigen::Vector2d ab = b - a;
              if (ab.squaredNorm() > 0) {
                const double t = std::clamp((centre - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
                best = std::min(best, (a + t * ab - centre).norm());
              }
              if (best <= 12.5) return true;
            }
            return false;
          },
          cam.height);
      EXPECT_EQ(r.value().ids, expected) << path.size() << " vertices, visible " << visible;
      EXPECT_GT(expected.size(), 20u);
    }
  }
}

TEST(ScreenSelection, PickTakesTheNearestPointUnderTheCursor) {
  const core::PointCloud c = makeScene(4);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  const Projector projector(cam, c);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{160, 120}, {30, 200}, {300, 20}}) {
    std::optional<std::uint32_t> expected;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::uint32_t i = 0; i < c.pointCount(); ++i) {
      const auto s = projector.project(c.positions[i]);
      if (s && std::hypot(s->x - x, s->y - y) <= 4 && s->depth < nearest) {
        nearest = s->depth;
        expected = i;
      }
    }
    auto r = pickPoint(cam, c, tree, x, y, 4);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value(), expected) << x << "," << y;
  }
}

// The GUI's way: one index of the whole view, asked for many shapes. Its answers must be the
// brute force's, as the one-shot tools' are (whose index covers their own bounds only).
TEST(ScreenSelection, IndexOfTheWholeViewAnswersEveryShapeLikeBruteForce) {
  const core::PointCloud c = makeScene(7);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  const std::vector<Eigen::Vector2d> polygon{{40, 30}, {280, 210}, {280, 30}, {40, 210}};
  const std::vector<Eigen::Vector2d> path{{20, 40}, {120, 60}, {200, 200}};
  const auto inPolygon = [&](const ScreenPoint& p) {
    const double x = std::floor(p.x) + 0.5, y = std::floor(p.y) + 0.5;
    bool inside = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const auto &a = polygon[i], &b = polygon[j];
      if ((a.y() > y) != (b.y() > y) && a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()) > x) inside = !inside;
    }
    return inside;
  };
  for (const auto& [visible, size] : {std::pair{true, 2.0}, std::pair{true, 3.0}, std::pair{false, 3.0}}) {
    const Reference ref(cam, c, size);
    ScreenOptions o;
    o.visibleOnly = visible;
    o.pointSizePx = size;
    ScreenIndex index;
    ASSERT_TRUE(index.build(cam, c, tree, o).ok());
    EXPECT_EQ(index.region().area(), 320u * 240u);
    for (const DepthRange& depth : {DepthRange{}, DepthRange{std::pair{4.5, 7.0}}}) {
      o.depthRange = depth;
      EXPECT_EQ(index.lasso(polygon, depth).ids, ref.select(o, inPolygon, cam.height)) << visible << " size " << size;
      EXPECT_EQ(index.rectangle(0, 0, 320, 240, depth).ids,
                ref.select(o, [](const ScreenPoint&) { return true; }, cam.height));
      EXPECT_EQ(index.brush(path, 9, depth).ids, selectBrush(cam, c, tree, path, 9, o).value().ids);
      EXPECT_EQ(index.lasso(polygon, depth).ids, selectLasso(cam, c, tree, polygon, o).value().ids);
    }
  }
}

// A build cancelled part-way (the window's camera moved again) ends with Cancelled and an empty
// index; the next build of the same index is whole again.
TEST(ScreenSelection, ACancelledBuildLeavesAnEmptyIndexAndTheNextIsWhole) {
  const core::PointCloud c = makeScene(1);
  const spatial::Octree tree(c);
  const Camera cam = sceneCamera(c);
  struct CancelAfter : core::ProgressSink {
    mutable int checks = 0;
    int allowed = 0;
    void report(double, std::string_view) override {}
    [[nodiscard]] bool isCancelRequested() const override { return ++checks > allowed; }
  };
  ScreenIndex index;
  ScreenOptions o;
  for (const int allowed : {0, 1}) {  // before the first block, and after it
    CancelAfter sink;
    sink.allowed = allowed;
    const auto s = index.build(cam, c, tree, o, {}, &sink);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().code, core::ErrorCode::Cancelled);
    EXPECT_EQ(index.binnedCount(), 0u);
    EXPECT_TRUE(index.rectangle(0, 0, 320, 240).ids.empty());
  }
  ASSERT_TRUE(index.build(cam, c, tree, o).ok());
  const Reference ref(cam, c, o.pointSizePx);
  EXPECT_EQ(index.rectangle(0, 0, 320, 240).ids, ref.select(o, [](const ScreenPoint&) { return true; }, cam.height));
}

// Pixel centres on a shape's edge belong to it: a rectangle from 10.5 to 20.5 holds pixels 10 to 20.
TEST(ScreenSpans, CentresOnTheEdgeAreInsideAndSpansAreClipped) {
  std::vector<PixelSpan> spans;
  const PixelBox screen{0, 0, 99, 49};
  rectangleSpans(20.5, 3.5, 10.5, 4.5, screen, spans);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].y, 3);
  EXPECT_EQ(spans[1].y, 4);
  EXPECT_EQ(spans[0].x0, 10);
  EXPECT_EQ(spans[0].x1, 21);
  spans.clear();
  rectangleSpans(-50, -50, 500, 10.4, screen, spans);  // clipped to the screen; row 10's centre is out
  ASSERT_EQ(spans.size(), 10u);
  EXPECT_EQ(spans.back().y, 9);
  EXPECT_EQ(spans.back().x0, 0);
  EXPECT_EQ(spans.back().x1, 100);
  spans.clear();
  // A triangle's spans equal a pixel-by-pixel even-odd test.
  const std::vector<Eigen::Vector2d> triangle{{5.5, 2.5}, {60.25, 40.5}, {1.0, 30.0}};
  polygonSpans(triangle, screen, spans);
  std::size_t inside = 0, spanned = 0;
  for (const auto& s : spans) spanned += static_cast<std::size_t>(s.x1 - s.x0);
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 100; ++x) {
      bool in = false;
      const double cx = x + 0.5, cy = y + 0.5;
      for (std::size_t i = 0, j = 2; i < 3; j = i++) {
        const auto &a = triangle[i], &b = triangle[j];
        if ((a.y() > cy) != (b.y() > cy) && a.x() + (cy - a.y()) / (b.y() - a.y()) * (b.x() - a.x()) > cx) in = !in;
      }
      inside += in ? 1 : 0;
    }
  }
  EXPECT_EQ(spanned, inside);
  EXPECT_GT(inside, 500u);
  spans.clear();
  const std::vector<Eigen::Vector2d> far{{1e300, 0}, {-1e300, 10}, {0, -1e300}};
  polygonSpans(far, screen, spans);  // huge but finite: no overflow, spans inside the screen only
  for (const auto& s : spans) EXPECT_TRUE(s.x0 >= 0 && s.x1 <= 100 && s.y >= 0 && s.y < 50);
}

TEST(ScreenSelection, DegenerateInputSelectsNothingOrFailsClearly) {
  const core::PointCloud c = makeScene(5);
  const spatial::Octree tree(c);
  Camera cam = sceneCamera(c);
  auto zero = selectRectangle(cam, c, tree, 50, 50, 50, 120);  // no width
  ASSERT_TRUE(zero.ok());
  EXPECT_TRUE(zero.value().ids.empty());
  const std::vector<Eigen::Vector2d> line{{10, 10}, {100, 100}};
  auto lasso = selectLasso(cam, c, tree, line);
  ASSERT_TRUE(lasso.ok());
  EXPECT_TRUE(lasso.value().ids.empty());
  auto off = selectRectangle(cam, c, tree, 400, 300, 500, 400);  // beyond the viewport
  ASSERT_TRUE(off.ok());
  EXPECT_TRUE(off.value().ids.empty());
  const core::PointCloud empty;
  const spatial::Octree none(empty);
  auto nothing = selectRectangle(cam, empty, none, 0, 0, 320, 240);
  ASSERT_TRUE(nothing.ok());
  EXPECT_TRUE(nothing.value().ids.empty());
  cam.view(0, 0) = std::numeric_limits<double>::quiet_NaN();
  auto bad = selectRectangle(cam, c, tree, 0, 0, 10, 10);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("camera"), std::string::npos);
  EXPECT_FALSE(pickPoint(cam, c, tree, 5, 5).ok());
}

}  // namespace
}  // namespace pcan::selection
