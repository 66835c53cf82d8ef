#include "annotation/groups_after.h"

namespace pcan::annotation {

core::Array<std::uint32_t> pointGroupsAfter(std::span<const std::uint32_t> pointGroups, const Change& change) {
  core::Array<std::uint32_t> after(pointGroups.begin(), pointGroups.end());
  for (std::size_t i = 0; i < change.points.size(); ++i) after[change.points[i]] = change.after[i];
  return after;
}

}  // namespace pcan::annotation
