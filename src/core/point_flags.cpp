#include "core/point_flags.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <mutex>

namespace pcan::core {

namespace {
// The bitmaps no growth holds now, every bit clear. Shared by all threads, not kept per thread:
// the window runs each click on a thread of its own, which had none (malloc happened to hand back
// the last one's pages), and a pool can be written ahead (preparePointFlags): the first click at
// 106 M points, 13 MB of new pages, 106-114 -> 79-83 ms (issue 16).
struct Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<PointFlags>> free;
};
Pool& pool() {
  static Pool p;
  return p;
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

ScopedPointFlags::ScopedPointFlags(std::size_t n) {
  const std::size_t words = (n + 63) / 64;
  {
    Pool& p = pool();
    const std::lock_guard lock(p.mutex);
    if (!p.free.empty()) {  // the largest: a smaller one would grow, a page at a time
      const auto largest = std::max_element(p.free.begin(), p.free.end(), [](const auto& a, const auto& b) {
        return a->m_words.size() < b->m_words.size();
      });
      m_flags = std::move(*largest);
      p.free.erase(largest);
    }
  }
  if (!m_flags) m_flags = std::make_unique<PointFlags>();
  if (m_flags->m_words.size() < words) m_flags->m_words.resize(words, 0);
}

ScopedPointFlags::~ScopedPointFlags() {
  assert(std::all_of(m_flags->m_words.begin(), m_flags->m_words.end(), [](std::uint64_t w) { return w == 0; }));
  Pool& p = pool();
  const std::lock_guard lock(p.mutex);
  p.free.push_back(std::move(m_flags));
}

void preparePointFlags(std::size_t n, std::size_t count) {
  std::vector<std::unique_ptr<ScopedPointFlags>> held;  // all at once: `count` distinct bitmaps
  for (std::size_t i = 0; i < count; ++i) held.push_back(std::make_unique<ScopedPointFlags>(n));
}

std::size_t pooledPointFlags() {
  Pool& p = pool();
  const std::lock_guard lock(p.mutex);
  return p.free.size();
}

}  // namespace pcan::core
