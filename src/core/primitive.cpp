#include "core/primitive.h"

namespace pcan::core {

int primitiveParameterCount(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::Plane:
      return 4;
    case PrimitiveType::Sphere:
      return 4;
    case PrimitiveType::Cylinder:
      return 7;
    case PrimitiveType::Cone:
      return 7;
    case PrimitiveType::Torus:
      return 8;
  }
  return 0;
}

std::string_view primitiveTypeName(PrimitiveType type) {
  switch (type) {
    case PrimitiveType::Plane:
      return "plane";
    case PrimitiveType::Sphere:
      return "sphere";
    case PrimitiveType::Cylinder:
      return "cylinder";
    case PrimitiveType::Cone:
      return "cone";
    case PrimitiveType::Torus:
      return "torus";
  }
  return "unknown";
}

std::optional<PrimitiveType> primitiveTypeFromCode(std::uint8_t code) {
  if (code >= 1 && code <= 5) return static_cast<PrimitiveType>(code);
  return std::nullopt;
}

}  // namespace pcan::core
