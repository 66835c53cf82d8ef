#pragma once
// Sorts point ids ascending, the form every selection answer takes (combine.h needs it). A query
// of 200 000 points takes 0.1 ms in the octree and 11 ms more through std::sort, so big answers go
// through an LSD radix sort of 11-bit digits instead (only as many passes as the largest id needs).

#include <cstdint>
#include <vector>

namespace pcan::selection {

void sortIds(std::vector<std::uint32_t>& ids);

}  // namespace pcan::selection
