#include "core/point_flags.h"

#include <algorithm>
#include <cassert>

namespace pcan::core {

namespace {
PointFlags& flagsOfThisThread() {
  thread_local PointFlags flags;
  return flags;
}
}  // namespace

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
