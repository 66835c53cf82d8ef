#pragma once
// The numeric types a file can store a value in (PLY's char..double, LAS and PCD alike).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace pcan::core {

enum class ScalarType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

[[nodiscard]] std::size_t scalarSize(ScalarType type);
[[nodiscard]] bool isIntegral(ScalarType type);
// PLY spelling: "char", "uchar", ..., "double" (the original names; writers use these).
[[nodiscard]] std::string_view plyTypeName(ScalarType type);
// Accepts both spellings: char/int8, uchar/uint8, short/int16, ushort/uint16, int/int32,
// uint/uint32, float/float32, double/float64.
[[nodiscard]] std::optional<ScalarType> parsePlyTypeName(std::string_view name);

}  // namespace pcan::core
