#pragma once
// Sorts point ids ascending, the form every selection answer takes (combine.h needs it). A query
// of 200 000 points takes 0.1 ms in the octree and 11 ms more through std::sort, so big answers go
// through an LSD radix sort of 11-bit digits instead (only as many passes as the largest id needs).

#include <cstdint>
#include <vector>

namespace pcan::selection {

void sortIds(std::vector<std::uint32_t>& ids);

// The same for ids known to be unique and below `universe` (the point ids of a cloud that size):
// many of them are sorted by a bit a point of the thread's flags (core/point_flags.h), in place,
// with no scratch array per id (a fresh one of 13 M ids cost 0.2 s of new pages at 100 M points).
void sortUniqueIds(std::vector<std::uint32_t>& ids, std::size_t universe);

}  // namespace pcan::selection
