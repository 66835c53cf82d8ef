#include "selection/combine.h"

#include <algorithm>
#include <iterator>

namespace pcan::selection {

std::vector<std::uint32_t> combine(const std::vector<std::uint32_t>& current, const std::vector<std::uint32_t>& result,
                                   CombineMode mode) {
  std::vector<std::uint32_t> out;
  switch (mode) {
    case CombineMode::Replace:
      return result;
    case CombineMode::Add:
      out.reserve(current.size() + result.size());
      std::set_union(current.begin(), current.end(), result.begin(), result.end(), std::back_inserter(out));
      break;
    case CombineMode::Subtract:
      out.reserve(current.size());
      std::set_difference(current.begin(), current.end(), result.begin(), result.end(), std::back_inserter(out));
      break;
    case CombineMode::Intersect:
      out.reserve(std::min(current.size(), result.size()));
      std::set_intersection(current.begin(), current.end(), result.begin(), result.end(), std::back_inserter(out));
      break;
  }
  return out;
}

}  // namespace pcan::selection
