#pragma once
// Small packed value types stored in the point arrays. Eigen maps them when maths is needed.

#include <cstdint>

namespace pcan::core {

struct Vec3f {
  float x, y, z;
  friend bool operator==(const Vec3f&, const Vec3f&) = default;
};

struct Rgb8 {
  std::uint8_t r, g, b;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

static_assert(sizeof(Vec3f) == 12 && sizeof(Rgb8) == 3, "point arrays must stay packed");

}  // namespace pcan::core
