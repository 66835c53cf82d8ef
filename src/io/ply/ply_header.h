#pragma once
// PLY header model and parser (docs/formats.md, "PLY").

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/scalar_type.h"

namespace pcan::io::ply {

enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Property {
  std::string name;
  core::ScalarType type = core::ScalarType::Float32;  // item type for lists
  bool isList = false;
  core::ScalarType listCountType = core::ScalarType::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::uint64_t headerLine = 0;  // where it was declared, for messages

  [[nodiscard]] bool hasLists() const;
  // Bytes per row in binary encodings; only meaningful when !hasLists().
  [[nodiscard]] std::size_t fixedRowBytes() const;
  [[nodiscard]] int findProperty(std::string_view name) const;  // -1 when absent
};

struct Header {
  Encoding encoding = Encoding::BinaryLittleEndian;
  std::vector<Element> elements;
  std::vector<std::string> comments;  // "comment" and "obj_info" lines, text after the keyword
  std::vector<std::string> notes;     // what was read past (free-text lines without "comment")
  std::size_t bodyOffset = 0;         // first byte after "end_header\n"
  std::uint64_t bodyFirstLine = 0;    // 1-based file line of the first body line

  [[nodiscard]] int findElement(std::string_view name) const;  // -1 when absent
};

// Parses the header at the start of [data, data + size). `path` is used in messages only.
[[nodiscard]] core::Result<Header> parseHeader(const char* data, std::size_t size, const std::string& path);

}  // namespace pcan::io::ply
