#include "selection/sort_ids.h"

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

}  // namespace pcan::selection
