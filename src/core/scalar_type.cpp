#include "core/scalar_type.h"

#include <array>

namespace pcan::core {

namespace {
struct TypeNames {
  ScalarType type;
  std::string_view classic;
  std::string_view sized;
};
constexpr std::array<TypeNames, 8> kNames{{
    {ScalarType::Int8, "char", "int8"},
    {ScalarType::UInt8, "uchar", "uint8"},
    {ScalarType::Int16, "short", "int16"},
    {ScalarType::UInt16, "ushort", "uint16"},
    {ScalarType::Int32, "int", "int32"},
    {ScalarType::UInt32, "uint", "uint32"},
    {ScalarType::Float32, "float", "float32"},
    {ScalarType::Float64, "double", "float64"},
}};
}  // namespace

std::size_t scalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 0;
}

bool isIntegral(ScalarType type) {
  return type != ScalarType::Float32 && type != ScalarType::Float64;
}

std::string_view plyTypeName(ScalarType type) {
  return kNames[static_cast<std::size_t>(type)].classic;
}

std::optional<ScalarType> parsePlyTypeName(std::string_view name) {
  for (const auto& n : kNames) {
    if (name == n.classic || name == n.sized) return n.type;
  }
  return std::nullopt;
}

}  // namespace pcan::core
