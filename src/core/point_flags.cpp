#include "core/point_flags.h"

#include <algorithm>
#include <bit>
#include <cassert>

namespace pcan::core {

namespace {
PointFlags& flagsOfThisThread() {
  thread_local PointFlags flags;
  return flags;
}
}  // namespace

std::size_t PointFlags::drain(std::uint32_t first, std::uint32_t last, std::uint32_t* out) {
  std::size_t count = 0;
  for (std::size_t w = first >> 6; w <= (last >> 6); ++w) {
    for (std::uint64_t bits = m_words[w]; bits != 0; bits &= bits - 1) {
      const auto bit = static_cast<std::uint32_t>(std::countr_zero(bits));
      const auto id = static_cast<std::uint32_t>(w * 64) + bit;
      if (id >= first && id <= last) {
        out[count++] = id;
        m_words[w] &= ~(std::uint64_t{1} << bit);
      }
    }
  }
  return count;
}

ScopedPointFlags::ScopedPointFlags(std::size_t n) : m_flags(&flagsOfThisThread()) {
  if (m_flags->m_inUse) m_flags = &m_own;
  m_flags->m_inUse = true;
  const std::size_t words = (n + 63) / 64;
  if (m_flags->m_words.size() < words) m_flags->m_words.resize(words, 0);
}

ScopedPointFlags::~ScopedPointFlags() {
  assert(std::all_of(m_flags->m_words.begin(), m_flags->m_words.end(), [](std::uint64_t w) { return w == 0; }));
  m_flags->m_inUse = false;
}

}  // namespace pcan::core
