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

// key(a, b) = the smallest k with a.b >= cos(k * 0.01 deg): the angle rounded up to 0.01 degree
// (0..18000), found without acos: a table over u = sqrt((1 - a.b) / 2) = sin(angle / 2), which is
// nearly linear in the angle, gives k at its cell's lower edge, and a step or two up finishes.
class AngleKeys {
 public:
  static constexpr std::uint32_t kMaxKey = 18000;
  static constexpr double kDegreesPerKey = 0.01;

  AngleKeys() : m_tables(tables()) {}

  [[nodiscard]] std::uint32_t key(const core::Vec3f& a, const core::Vec3f& b) const {
    // In double: a float dot product cannot tell angles below about 0.02 degree from 0.
    const double dot = std::clamp(double{a.x} * b.x + double{a.y} * b.y + double{a.z} * b.z, -1.0, 1.0);
    const double u = std::sqrt(std::max(0.0, (1.0 - dot) * 0.5));
    std::uint32_t k = m_tables.start[std::min<std::size_t>(kCells - 1, static_cast<std::size_t>(u * kCells))];
    while (k < kMaxKey && m_tables.cosine[k] > dot) ++k;
    return k;
  }

 private:
  static constexpr std::size_t kCells = 1 << 16;
  struct Tables {
    std::vector<double> cosine;        // cos(k * 0.01 deg), k = 0..kMaxKey
    std::vector<std::uint32_t> start;  // per cell of u: the key of its lower edge
  };
  static const Tables& tables() {
    static const Tables t = [] {
      Tables made;
      made.cosine.resize(kMaxKey + 1);
      for (std::uint32_t k = 0; k <= kMaxKey; ++k) {
        made.cosine[k] = std::cos(k * kDegreesPerKey * std::numbers::pi / 180.0);
      }
      made.start.resize(kCells);
      for (std::size_t c = 0; c < kCells; ++c) {
        // The smallest angle of the cell, 2 asin(u), in keys, rounded down and one lower to be safe
        // against float rounding: key() only ever steps up from it.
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
