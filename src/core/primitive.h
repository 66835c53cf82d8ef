#pragma once
// Geometric primitives a group may carry (thesis table 4.1), parameters in the global frame, metres.
// The thesis's cylinder has only axis and radius, which does not locate it; ours adds a point on
// the axis. Angles are radians.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pcan::core {

enum class PrimitiveType : std::uint8_t { Plane = 1, Sphere = 2, Cylinder = 3, Cone = 4, Torus = 5 };

struct Primitive {
  PrimitiveType type = PrimitiveType::Plane;
  // Packed parameters, meaning by type (docs/formats.md, GLF):
  //   Plane    n.x n.y n.z d              (n.p + d = 0, |n| = 1)
  //   Sphere   c.x c.y c.z r
  //   Cylinder p.x p.y p.z a.x a.y a.z r  (p on the axis, a unit axis)
  //   Cone     apex.x apex.y apex.z a.x a.y a.z halfAngle
  //   Torus    c.x c.y c.z a.x a.y a.z minorR majorR
  std::array<double, 8> parameters{};

  friend bool operator==(const Primitive&, const Primitive&) = default;
};

// Number of meaningful entries of Primitive::parameters for a type (4, 4, 7, 7, 8).
[[nodiscard]] int primitiveParameterCount(PrimitiveType type);
[[nodiscard]] std::string_view primitiveTypeName(PrimitiveType type);
[[nodiscard]] std::optional<PrimitiveType> primitiveTypeFromCode(std::uint8_t code);

}  // namespace pcan::core
