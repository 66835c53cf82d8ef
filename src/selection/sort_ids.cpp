#include "selection/sort_ids.h"

#include "core/point_flags.h"

#include <algorithm>
#include <array>
#include <utility>

namespace pcan::selection {

namespace {
constexpr std::size_t kRadixFrom = 4096;  // below, std::sort is as fast
constexpr unsigned kDigitBits = 11;
constexpr std::uint32_t kDigits = 1u << kDigitBits;
}  // namespace

void sortIds(std::vector<std::uint32_t>& ids) {
  if (ids.size() < kRadixFrom) {
    std::sort(ids.begin(), ids.end());
    return;
  }
  const std::uint32_t largest = *std::max_element(ids.begin(), ids.end());
  std::vector<std::uint32_t> scratch(ids.size());
  for (unsigned shift = 0; shift < 32 && (largest >> shift) != 0; shift += kDigitBits) {
    std::array<std::uint32_t, kDigits> start{};
    for (std::uint32_t id : ids) ++start[(id >> shift) & (kDigits - 1)];
    std::uint32_t sum = 0;
    for (std::uint32_t& s : start) sum += std::exchange(s, sum);
    for (std::uint32_t id : ids) scratch[start[(id >> shift) & (kDigits - 1)]++] = id;
    ids.swap(scratch);
  }
}

void sortUniqueIds(std::vector<std::uint32_t>& ids, std::size_t universe) {
  // Few against the universe: the sweep over its bits would cost more than sorting them.
  if (ids.size() < kRadixFrom || ids.size() * 64 < universe) return sortIds(ids);
  const auto [low, high] = std::minmax_element(ids.begin(), ids.end());
  const std::uint32_t first = *low, last = *high;
  core::ScopedPointFlags flags(std::size_t{last} + 1);
  for (std::uint32_t id : ids) flags->set(id);
  flags->drain(first, last, ids.data());
}

}  // namespace pcan::selection
