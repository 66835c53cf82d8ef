#pragma once
// PointFlags: one bit a point of a cloud, for growths that must know which points they took.
//
// A one-click runs per mouse move and takes thousands of points of a cloud of 100 M: a fresh flag
// array a click costs more than the growth (100 MB of new pages at 15 us each, issue 16), so the
// bitmaps (n / 8 bytes each) are kept in a pool, one for each growth running at once, and every
// user clears the bits it set before it returns, by the ids it kept anyway (ScopedPointFlags does it).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace pcan::core {

class PointFlags {
 public:
  [[nodiscard]] bool test(std::uint32_t i) const { return (m_words[i >> 6] >> (i & 63)) & 1u; }
  void set(std::uint32_t i) { m_words[i >> 6] |= std::uint64_t{1} << (i & 63); }
  void reset(std::uint32_t i) { m_words[i >> 6] &= ~(std::uint64_t{1} << (i & 63)); }
  // Sets the bit; true when it was clear.
  bool take(std::uint32_t i) {
    std::uint64_t& w = m_words[i >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    const bool wasClear = (w & bit) == 0;
    w |= bit;
    return wasClear;
  }
  void reset(std::span<const std::uint32_t> ids) {
    for (std::uint32_t i : ids) reset(i);
  }
  // Writes the points set among [first, last] to `out` in ascending order, clearing them as it
  // goes; returns how many. A sort of unique ids in O(ids + range / 64).
  std::size_t drain(std::uint32_t first, std::uint32_t last, std::uint32_t* out);

 private:
  friend class ScopedPointFlags;
  std::vector<std::uint64_t> m_words;  // every bit clear between uses
};

// Flags for points [0, n), all clear, from the pool (new ones when every pooled one is in use, by
// any thread or by a scope around this one), given back at the scope's end. The owner resets the
// bits it set (PointFlags::reset with the ids it took) before the scope ends; a debug build checks
// that it did.
class ScopedPointFlags {
 public:
  explicit ScopedPointFlags(std::size_t n);
  ~ScopedPointFlags();
  ScopedPointFlags(const ScopedPointFlags&) = delete;
  ScopedPointFlags& operator=(const ScopedPointFlags&) = delete;
  PointFlags& operator*() { return *m_flags; }
  PointFlags* operator->() { return m_flags.get(); }

 private:
  std::unique_ptr<PointFlags> m_flags;
};

// Makes the pool hold `count` bitmaps of n points at least, their pages written: called ahead (the
// document's IndexCache::prepare, after a file opens), so that the first growth does not pay for
// them (25-30 ms of the first click at 106 M points).
void preparePointFlags(std::size_t n, std::size_t count);
// How many bitmaps the pool holds that no scope has taken.
[[nodiscard]] std::size_t pooledPointFlags();

}  // namespace pcan::core
