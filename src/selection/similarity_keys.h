#pragma once
// Integer keys for the similarity of two pixels (internal to the selection module), so that the
// region growing's queue can bucket them: colours by their squared RGB distance, normals by their
// angle in hundredths of a degree, rounded up.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/vec.h"

namespace pcan::selection {

inline constexpr std::uint32_t kMaxColourKey = 3 * 255 * 255;

[[nodiscard]] inline std::uint32_t colourKey(const core::Rgb8& a, const core::Rgb8& b) {
  const int dr = int{a.r} - int{b.r}, dg = int{a.g} - int{b.g}, db = int{a.b} - int{b.b};
  return static_cast<std::uint32_t>(dr * dr + dg * dg + db * db);
}

// key(a, b) for unit normals: the angle between them rounded up to 0.01 degree (0..18000), that is
// the smallest k with u <= sin(k * 0.005 deg), where u = |a - b| / 2 = sin(angle / 2). The chord
// is exact in float even for tiny angles (a dot product is not: it cannot tell 0.02 degree from
// 0), and needs no acos: a table over u gives k at its cell's lower edge, a step or two up ends.
class AngleKeys {
 public:
  static constexpr std::uint32_t kMaxKey = 18000;
  static constexpr double kDegreesPerKey = 0.01;

  AngleKeys() : m_tables(tables()) {}

  [[nodiscard]] std::uint32_t key(const core::Vec3f& a, const core::Vec3f& b) const {
    const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    const float u = std::min(1.0f, 0.5f * std::sqrt(dx * dx + dy * dy + dz * dz));
    std::uint32_t k = m_tables.start[std::min<std::size_t>(kCells - 1, static_cast<std::size_t>(u * kCells))];
    while (k < kMaxKey && m_tables.halfChord[k] < u) ++k;
    return k;
  }

 private:
  static constexpr std::size_t kCells = 1 << 16;
  struct Tables {
    std::vector<float> halfChord;      // sin(k * 0.005 deg), k = 0..kMaxKey
    std::vector<std::uint32_t> start;  // per cell of u: a key at or below that of its lower edge
  };
  static const Tables& tables() {
    static const Tables t = [] {
      Tables made;
      made.halfChord.resize(kMaxKey + 1);
      for (std::uint32_t k = 0; k <= kMaxKey; ++k) {
        made.halfChord[k] = static_cast<float>(std::sin(k * kDegreesPerKey * 0.5 * std::numbers::pi / 180.0));
      }
      made.start.resize(kCells);
      for (std::size_t c = 0; c < kCells; ++c) {
        // The cell's smallest angle, 2 asin(u), in keys, rounded down and one lower against float
        // rounding: key() only ever steps up from it.
        const double degrees = 2.0 * std::asin(static_cast<double>(c) / kCells) * 180.0 / std::numbers::pi;
        const auto k = static_cast<std::int64_t>(std::floor(degrees / kDegreesPerKey)) - 1;
        made.start[c] = static_cast<std::uint32_t>(std::clamp<std::int64_t>(k, 0, kMaxKey));
      }
      return made;
    }();
    return t;
  }
  const Tables& m_tables;
};

}  // namespace pcan::selection
