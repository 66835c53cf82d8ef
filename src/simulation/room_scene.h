#pragma once
// The default simulated environment: a furnished L-shaped room (8 x 6 m with a 3 x 2 m corner cut
// out, 2.8 m high) with windows and a door that rays leave through, a table with legs, chairs, a
// shelf, a cabinet, a ball (sphere), a column and a pipe (cylinders), a lamp shade (cone) and two
// rings (tori). The seed moves and turns the furniture a little and places the scanners.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "simulation/scene.h"

namespace pcan::simulation {

struct ScannerPose {
  Eigen::Vector3d position;  // global frame, metres
  double yaw = 0;            // radians about +z: the scan's local x axis in the global frame
};

[[nodiscard]] Scene makeFurnishedRoom(std::uint64_t seed);
// The same room furnished otherwise, by the seed: 2-5 chairs about the table, the shelf or a
// second cabinet, 1-2 balls, 1-3 boxes on the floor, the column, pipe, lamp and one ring; clear of
// furnishedRoomScanners' first three spots (the annotation benchmark's other rooms, issue 18).
[[nodiscard]] Scene makeRefurnishedRoom(std::uint64_t seed);

// `count` scanner positions inside that room, spread out, clear of the furniture, deterministic.
[[nodiscard]] std::vector<ScannerPose> furnishedRoomScanners(int count, std::uint64_t seed);

// A floor of `rooms` furnished rooms (seeds seed, seed + 1, ...) on a grid 9 m by 7 m apart, each
// object's name prefixed with its room ("room 2 table 1"): the scale benchmark's building (issue 16).
[[nodiscard]] Scene makeFloorOfRooms(int rooms, std::uint64_t seed);
// `perRoom` scanners in each room of that floor, room by room.
[[nodiscard]] std::vector<ScannerPose> floorOfRoomsScanners(int rooms, int perRoom, std::uint64_t seed);

}  // namespace pcan::simulation
