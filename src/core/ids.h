#pragma once
// Distinct id types, so a point id can never be passed where a map id is expected.

#include <compare>
#include <cstdint>

namespace pcan::core {

template <typename Tag, typename Rep>
struct StrongId {
  Rep value{};
  constexpr StrongId() = default;
  constexpr explicit StrongId(Rep v) : value(v) {}
  friend constexpr auto operator<=>(StrongId, StrongId) = default;
};

using PointId = StrongId<struct PointIdTag, std::uint32_t>;  // index into PointCloud arrays
using MapId = StrongId<struct MapIdTag, std::uint16_t>;      // index into Dataset::maps
using GroupId = StrongId<struct GroupIdTag, std::uint32_t>;
using LabelId = StrongId<struct LabelIdTag, std::uint32_t>;
using PixelIndex = StrongId<struct PixelIndexTag, std::uint32_t>;  // row * cols + col in a map

// A panoramic map's pixel -> point link for a pixel that saw nothing.
inline constexpr std::int32_t kInvalidPoint = -1;

// The most points a dataset may hold: point ids are 32-bit everywhere, and a map's pixel -> point
// link is a signed 32-bit index. Readers refuse a count beyond it with an error, never wrap.
inline constexpr std::uint64_t kMaxPoints = 0x7fffffffu;

}  // namespace pcan::core
