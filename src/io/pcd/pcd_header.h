#pragma once
// The header of a PCD file (PCL's Point Cloud Data, versions 0.5-0.7): docs/formats.md, "PCD".
//
// Lines of "KEYWORD values" up to and including DATA: VERSION, FIELDS (COLUMNS in 0.5), SIZE,
// TYPE (I, U, F), COUNT (1 each when absent), WIDTH, HEIGHT, VIEWPOINT (tx ty tz qw qx qy qz),
// POINTS (WIDTH x HEIGHT when absent), DATA (ascii, binary, binary_compressed); '#' comments.
// Keywords in any case. Every inconsistency is an error naming the file and the header's line.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace pcan::io::pcd {

enum class Encoding { Ascii, Binary, BinaryCompressed };

struct Field {
  std::string name;
  char type = 'F';          // 'I' signed, 'U' unsigned, 'F' floating point
  std::uint32_t size = 4;   // bytes of one value: 1, 2, 4 or 8 (F: 4 or 8)
  std::uint32_t count = 1;  // values a point (a histogram's bins, for instance)
  std::size_t offset = 0;   // bytes into a binary row (the sum of the earlier fields' size x count)
  [[nodiscard]] std::size_t bytes() const { return std::size_t{size} * count; }
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0, height = 1, points = 0;
  bool hasViewpoint = false;
  Eigen::Vector3d viewTranslation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond viewRotation = Eigen::Quaterniond::Identity();
  Encoding encoding = Encoding::Ascii;
  std::size_t rowBytes = 0;    // of a binary row: every field's bytes
  std::size_t bodyOffset = 0;  // the byte after the DATA line
  std::uint64_t dataLine = 0;  // the DATA line's number (the ascii body starts after it)

  // Width and height both above one: an image's grid (PCL's "organized"), read as a map.
  [[nodiscard]] bool organized() const { return width > 1 && height > 1; }
  // The index of the field with this name (any case), or -1.
  [[nodiscard]] int find(const std::string& name) const;
};

[[nodiscard]] core::Result<Header> parseHeader(const char* data, std::size_t size, const std::string& path);

}  // namespace pcan::io::pcd
