#include "simulation/room_scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <type_traits>
#include <variant>

#include "simulation/random.h"

namespace pcan::simulation {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
constexpr double kHeight = 2.8;
constexpr double kPi = std::numbers::pi;

// Floor outline, counter-clockwise (interior on the left of each wall).
const std::array<Vector2d, 6> kOutline = {Vector2d(0, 0), Vector2d(8, 0), Vector2d(8, 4),
                                          Vector2d(5, 4), Vector2d(5, 6), Vector2d(0, 6)};

struct Opening {
  int wall;       // index of the wall starting at kOutline[wall]
  double s0, s1;  // along the wall from its start, metres
  double z0, z1;
};
const std::array<Opening, 4> kOpenings = {{{0, 1.5, 2.7, 0.9, 2.1},  // windows
                                           {0, 5.0, 6.2, 0.9, 2.1},
                                           {1, 1.2, 2.8, 1.0, 2.0},
                                           {5, 0.6, 1.5, 0.0, 2.1}}};  // door

SurfaceLook look(std::string object, std::string className, core::Rgb8 colour, float reflectivity) {
  return {std::move(object), std::move(className), colour, reflectivity};
}

// Floor (normal up) or ceiling (normal down) covering the L outline.
PlanarPatch horizontalPatch(double z, bool facingUp) {
  PlanarPatch p;
  p.origin = Vector3d(0, 0, z);
  if (facingUp) {
    p.u = Vector3d::UnitX();
    p.v = Vector3d::UnitY();
    p.areas = {{0, 0, 8, 4}, {0, 4, 5, 6}};
  } else {
    p.u = Vector3d::UnitY();
    p.v = Vector3d::UnitX();
    p.areas = {{0, 0, 4, 8}, {4, 0, 6, 5}};
  }
  return p;
}

void addRoomShell(Scene& scene) {
  scene.add(look("floor", "floor", {150, 110, 80}, 0.45f), horizontalPatch(0, true));
  scene.add(look("ceiling", "ceiling", {235, 235, 230}, 0.8f), horizontalPatch(kHeight, false));
  for (int w = 0; w < static_cast<int>(kOutline.size()); ++w) {
    const Vector2d a = kOutline[w], b = kOutline[(w + 1) % kOutline.size()];
    const double length = (b - a).norm();
    // Origin at the wall's end, u back along it, v up: u x v is the wall's left side, the interior.
    PlanarPatch p;
    p.origin = Vector3d(b.x(), b.y(), 0);
    const Vector2d back = (a - b) / length;
    p.u = Vector3d(back.x(), back.y(), 0);
    p.v = Vector3d::UnitZ();
    p.areas = {{0, 0, length, kHeight}};
    for (const Opening& o : kOpenings) {
      if (o.wall == w) p.holes.push_back({length - o.s1, o.z0, length - o.s0, o.z1});
    }
    const auto shade = static_cast<std::uint8_t>(200 + 8 * w);
    scene.add(look("wall " + std::to_string(w + 1), "wall", {shade, shade, 190}, 0.7f), std::move(p));
  }
}

Vector3d planar(const Vector2d& xy, double z) {
  return {xy.x(), xy.y(), z};
}

Vector2d turned(const Vector2d& v, double yaw) {
  return Eigen::Rotation2Dd(yaw) * v;
}

void addVerticalLegs(Scene& scene, const SurfaceLook& l, const Vector2d& centre, double yaw, const Vector2d& half,
                     double radius, double length) {
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Vector2d at = centre + turned(Vector2d(sx * half.x(), sy * half.y()), yaw);
      scene.add(l, CylinderSurface{planar(at, 0), Vector3d::UnitZ(), radius, length});
    }
  }
}

void addTable(Scene& scene, const Vector2d& centre, double yaw) {
  const auto l = look("table 1", "table", {120, 72, 40}, 0.5f);
  scene.addBox(l, planar(centre, 0.74), {0.8, 0.45, 0.02}, yaw);
  addVerticalLegs(scene, l, centre, yaw, {0.72, 0.37}, 0.03, 0.72);
}

// Seat at `centre`, facing local +y (yaw turns it), back on the -y edge.
void addChair(Scene& scene, int number, const Vector2d& centre, double yaw) {
  const auto l = look("chair " + std::to_string(number), "chair", {40, 90, 160}, 0.4f);
  scene.addBox(l, planar(centre, 0.45), {0.22, 0.22, 0.02}, yaw);
  scene.addBox(l, planar(centre + turned(Vector2d(0, -0.205), yaw), 0.72), {0.22, 0.015, 0.25}, yaw);
  addVerticalLegs(scene, l, centre, yaw, {0.19, 0.19}, 0.015, 0.43);
}

void addShelf(Scene& scene) {
  const auto l = look("shelf 1", "shelf", {190, 160, 110}, 0.55f);
  const double y = 5.8;  // against the north wall (y = 6), 0.4 m deep
  for (double x : {1.81, 3.59}) scene.addBox(l, {x, y, 0.9}, {0.01, 0.19, 0.9});
  for (double z : {0.05, 0.45, 0.85, 1.25, 1.79}) scene.addBox(l, {2.7, y, z}, {0.88, 0.19, 0.01});
}

// The room's fixed pieces: a column in the north-west and a pipe along the north wall.
void addColumnAndPipe(Scene& scene) {
  scene.add(look("column 1", "column", {170, 170, 170}, 0.6f),
            CylinderSurface{{1.2, 4.7, 0}, Vector3d::UnitZ(), 0.2, kHeight});
  scene.add(look("pipe 1", "pipe", {60, 140, 60}, 0.5f),
            CylinderSurface{{0, 5.85, 2.45}, Vector3d::UnitX(), 0.05, 5.0});
}

void addLamp(Scene& scene, const Vector2d& over) {
  const auto l = look("lamp 1", "lamp", {230, 200, 60}, 0.6f);
  const Vector3d apex = planar(over, 2.15);
  scene.add(l, ConeSurface{apex, -Vector3d::UnitZ(), 35.0 * kPi / 180.0, 0.08, 0.32});
  scene.add(l, CylinderSurface{apex, Vector3d::UnitZ(), 0.006, kHeight - apex.z()});  // the cord
}

}  // namespace

Scene makeFurnishedRoom(std::uint64_t seed) {
  SeededStream jitter(seed, 1);
  Scene scene;
  addRoomShell(scene);

  const Vector2d table(3.0 + jitter.uniform(-0.1, 0.1), 2.0 + jitter.uniform(-0.1, 0.1));
  const double tableYaw = jitter.uniform(-0.15, 0.15);
  addTable(scene, table, tableYaw);
  addChair(scene, 1, table + turned({-0.4, -0.8}, tableYaw), tableYaw + jitter.uniform(-0.3, 0.3));
  addChair(scene, 2, table + turned({0.4, 0.8}, tableYaw), tableYaw + kPi + jitter.uniform(-0.3, 0.3));
  addChair(scene, 3, table + turned({1.2, 0.0}, tableYaw), tableYaw + kPi / 2 + jitter.uniform(-0.3, 0.3));
  addShelf(scene);
  scene.addBox(look("cabinet 1", "cabinet", {90, 90, 95}, 0.5f), {7.3, 0.6, 0.45}, {0.3, 0.3, 0.45},
               jitter.uniform(-0.05, 0.05));
  scene.add(look("ball 1", "ball", {200, 40, 40}, 0.6f),
            SphereSurface{{6.0 + jitter.uniform(-0.1, 0.1), 3.2 + jitter.uniform(-0.1, 0.1), 0.25}, 0.25});
  addColumnAndPipe(scene);
  addLamp(scene, table);
  scene.add(look("ring 1", "ring", {250, 120, 20}, 0.7f),
            TorusSurface{{4.92, 5.0, 1.5}, Vector3d::UnitX(), 0.28, 0.06});
  scene.add(look("ring 2", "ring", {250, 120, 20}, 0.7f),
            TorusSurface{planar(table + turned({0.45, 0.15}, tableYaw), 0.76 + 0.025), Vector3d::UnitZ(), 0.1, 0.025});
  return scene;
}

Scene makeRefurnishedRoom(std::uint64_t seed) {
  SeededStream draw(seed, 3);
  Scene scene;
  addRoomShell(scene);
  // Where furnishedRoomScanners' first three spots leave room: the table zone, the east end, the
  // north-east corner of the L and the north wall.
  const Vector2d table(3.0 + draw.uniform(-0.1, 0.1), 2.0 + draw.uniform(-0.1, 0.1));
  const double tableYaw = draw.uniform(-0.4, 0.4);
  addTable(scene, table, tableYaw);
  const std::array<Vector2d, 5> seats = {Vector2d(-0.4, -0.8), Vector2d(0.4, 0.8), Vector2d(1.2, 0.0),
                                         Vector2d(-1.2, 0.0), Vector2d(0.4, -0.8)};
  const int chairs = 2 + static_cast<int>(seed % 4);
  for (int k = 0; k < chairs; ++k) {
    const Vector2d offset = seats[static_cast<std::size_t>(k)];
    const double facing = std::atan2(offset.x(), -offset.y());  // the seat's +y towards the table
    addChair(scene, k + 1, table + turned(offset, tableYaw), tableYaw + facing + draw.uniform(-0.3, 0.3));
  }
  if (seed % 2 == 0) addShelf(scene);
  scene.addBox(look("cabinet 1", "cabinet", {90, 90, 95}, 0.5f), {7.3, 0.6, 0.45}, {0.3, 0.3, 0.45},
               draw.uniform(-0.05, 0.05));
  if (seed % 2 == 1) {
    scene.addBox(look("cabinet 2", "cabinet", {110, 80, 60}, 0.5f), {4.6, 5.6, 0.6}, {0.3, 0.3, 0.6},
                 draw.uniform(-0.05, 0.05));
  }
  const int balls = 1 + static_cast<int>((seed / 2) % 2);
  const std::array<Vector2d, 2> ballAt = {Vector2d(6.0, 3.2), Vector2d(5.2, 0.6)};
  for (int k = 0; k < balls; ++k) {
    const Vector2d at =
        ballAt[static_cast<std::size_t>(k)] + Vector2d(draw.uniform(-0.1, 0.1), draw.uniform(-0.1, 0.1));
    scene.add(look("ball " + std::to_string(k + 1), "ball", {200, 40, 40}, 0.6f),
              SphereSurface{planar(at, 0.25), 0.25});
  }
  const int boxes = 1 + static_cast<int>((seed / 3) % 3);
  for (int k = 0; k < boxes; ++k) {
    scene.addBox(look("box " + std::to_string(k + 1), "box", {170, 130, 80}, 0.5f), {7.4, 3.5 - 0.5 * k, 0.2},
                 {0.2, 0.2, 0.2}, draw.uniform(-0.3, 0.3));
  }
  addColumnAndPipe(scene);
  addLamp(scene, table);
  scene.add(look("ring 1", "ring", {250, 120, 20}, 0.7f),
            TorusSurface{planar(table + turned({0.45, 0.15}, tableYaw), 0.76 + 0.025), Vector3d::UnitZ(), 0.1, 0.025});
  return scene;
}

std::vector<ScannerPose> furnishedRoomScanners(int count, std::uint64_t seed) {
  // Hand-placed spots clear of the furniture, in the order a surveyor would use them.
  const std::array<Vector2d, 6> spots = {Vector2d(1.4, 1.1), Vector2d(6.5, 2.0), Vector2d(3.0, 4.6),
                                         Vector2d(4.6, 3.0), Vector2d(0.8, 2.6), Vector2d(7.2, 3.4)};
  SeededStream draw(seed, 2);
  std::vector<ScannerPose> poses;
  for (int i = 0; i < count; ++i) {
    Vector2d at = spots[static_cast<std::size_t>(i) % spots.size()];
    // Beyond the hand-placed spots, nearby variants of them.
    if (i >= static_cast<int>(spots.size())) at += Vector2d(draw.uniform(-0.3, 0.3), draw.uniform(-0.3, 0.3));
    poses.push_back({planar(at, 1.5 + draw.uniform(-0.1, 0.1)), draw.uniform(-kPi, kPi)});
  }
  return poses;
}

namespace {

constexpr double kRoomPitchX = 9.0, kRoomPitchY = 7.0;

Eigen::Vector3d roomOffset(int room, int rooms) {
  const int perRow = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(rooms)))));
  return {kRoomPitchX * (room % perRow), kRoomPitchY * (room / perRow), 0};
}

SurfaceShape moved(SurfaceShape shape, const Eigen::Vector3d& by) {
  std::visit(
      [&](auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, PlanarPatch>) s.origin += by;
        else if constexpr (std::is_same_v<S, CylinderSurface>) s.base += by;
        else if constexpr (std::is_same_v<S, ConeSurface>) s.apex += by;
        else s.centre += by;  // sphere, torus
      },
      shape);
  return shape;
}

}  // namespace

Scene makeFloorOfRooms(int rooms, std::uint64_t seed) {
  Scene floor;
  for (int r = 0; r < rooms; ++r) {
    const Scene room = makeFurnishedRoom(seed + static_cast<std::uint64_t>(r));
    const std::string prefix = "room " + std::to_string(r + 1) + " ";
    for (const SceneSurface& s : room.surfaces()) {
      floor.add({prefix + s.objectName, s.className, s.colour, s.reflectivity}, moved(s.shape, roomOffset(r, rooms)));
    }
  }
  return floor;
}

std::vector<ScannerPose> floorOfRoomsScanners(int rooms, int perRoom, std::uint64_t seed) {
  std::vector<ScannerPose> poses;
  for (int r = 0; r < rooms; ++r) {
    for (ScannerPose p : furnishedRoomScanners(perRoom, seed + static_cast<std::uint64_t>(r))) {
      p.position += roomOffset(r, rooms);
      poses.push_back(p);
    }
  }
  return poses;
}

}  // namespace pcan::simulation
