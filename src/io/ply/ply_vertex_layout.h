#pragma once
// How the properties of a PLY 'vertex' element map onto PointCloud arrays; shared by the ascii and
// binary body parsers.

#include <string>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "io/ply/ply_header.h"

namespace pcan::io::ply {

enum class Slot { X, Y, Z, NormalX, NormalY, NormalZ, Red, Green, Blue, Alpha, Intensity, Curvature, Extra, Skip };

struct Column {
  std::string name;  // as declared, for messages
  Slot slot = Slot::Skip;
  core::ScalarType type = core::ScalarType::Float32;
  bool isList = false;
  core::ScalarType listCountType = core::ScalarType::UInt8;
  std::size_t byteOffset = 0;    // within a binary row (fixed-size rows only)
  int extraIndex = -1;           // index into PointCloud::extraFields for Slot::Extra
  bool isCopiedAsGroup = false;  // binary fast path copies it with its two neighbours
};

struct VertexLayout {
  std::vector<Column> columns;         // one per property, in file order
  bool coordinatesNeedOrigin = false;  // x/y/z stored as double or as 32-bit integers
};

// Maps the element's properties; prepares `cloud`'s optional arrays and extra fields (sized 0).
// Fails when x, y or z is missing or is a list.
[[nodiscard]] core::Result<VertexLayout> mapVertexProperties(const Element& vertex, core::PointCloud& cloud,
                                                             const std::string& path);
// Allocates every array the layout fills for `count` points.
void allocateVertexArrays(const VertexLayout& layout, core::PointCloud& cloud, std::size_t count);

// Colour channel conversion: uchar/char bits as they are, ushort scaled down, floats in [0,1] scaled
// up, everything clamped to 0..255.
template <typename T>
inline std::uint8_t toColourByte(T v) {
  if constexpr (std::is_floating_point_v<T>) {
    const double scaled = static_cast<double>(v) * 255.0 + 0.5;
    if (!(scaled > 0.0)) return 0;  // also NaN
    return scaled >= 255.0 ? 255 : static_cast<std::uint8_t>(scaled);
  } else if constexpr (sizeof(T) == 1) {
    return static_cast<std::uint8_t>(v);
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return static_cast<std::uint8_t>(v / 257);
  } else {
    return v < 0 ? 0 : (v > 255 ? 255 : static_cast<std::uint8_t>(v));
  }
}

}  // namespace pcan::io::ply
