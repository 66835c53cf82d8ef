#pragma once
// Neighbour: one answer of a neighbour query (KdTree, Octree).

#include <cstdint>

namespace pcan::spatial {

struct Neighbour {
  std::uint32_t id;  // index into the cloud
  float squaredDistanceM2;
  friend bool operator==(const Neighbour&, const Neighbour&) = default;
};

}  // namespace pcan::spatial
