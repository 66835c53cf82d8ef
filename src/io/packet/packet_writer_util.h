#pragma once
// Small helpers the packet writers share: preamble and length-prefixed strings.

#include <string>

#include "core/error.h"
#include "io/common/atomic_file.h"

namespace pcan::io::packet {

inline core::Status writePreamble(AtomicFileWriter& out, const char (&magic)[9], std::uint32_t version) {
  if (auto s = out.write(magic, 8); !s) return s;
  if (auto s = out.writeValue(version); !s) return s;
  return out.writeValue(std::uint32_t{0});
}

// uint16 length + bytes; longer strings are refused rather than cut.
inline core::Status writeString(AtomicFileWriter& out, const std::string& text) {
  if (text.size() > 0xFFFF) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "name longer than 65535 bytes: '" + text.substr(0, 40) + "...'", out.targetPath());
  }
  if (auto s = out.writeValue(static_cast<std::uint16_t>(text.size())); !s) return s;
  return out.write(text);
}

template <typename A>
core::Status writeArray(AtomicFileWriter& out, const A& array) {
  return out.write(array.data(), array.size() * sizeof(typename A::value_type));
}

}  // namespace pcan::io::packet
