#pragma once
// A value's little-endian bytes appended to a binary writer's row (the PCD and LAS writers).

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/scalar_type.h"

namespace pcan::io {

template <typename T>
void appendBytes(std::vector<std::uint8_t>& out, T v) {
  out.resize(out.size() + sizeof v);
  std::memcpy(out.data() + out.size() - sizeof v, &v, sizeof v);
}

// v converted to `type` (as an extra field is written back with its source type).
inline void appendScalar(std::vector<std::uint8_t>& out, core::ScalarType type, double v) {
  using core::ScalarType;
  switch (type) {
    case ScalarType::Int8:
      appendBytes(out, static_cast<std::int8_t>(v));
      break;
    case ScalarType::UInt8:
      appendBytes(out, static_cast<std::uint8_t>(v));
      break;
    case ScalarType::Int16:
      appendBytes(out, static_cast<std::int16_t>(v));
      break;
    case ScalarType::UInt16:
      appendBytes(out, static_cast<std::uint16_t>(v));
      break;
    case ScalarType::Int32:
      appendBytes(out, static_cast<std::int32_t>(v));
      break;
    case ScalarType::UInt32:
      appendBytes(out, static_cast<std::uint32_t>(v));
      break;
    case ScalarType::Float32:
      appendBytes(out, static_cast<float>(v));
      break;
    case ScalarType::Float64:
      appendBytes(out, v);
      break;
  }
}

}  // namespace pcan::io
