#pragma once
// One click on an object, and completing a selection across scans (issue 15; the selection
// module's tools 8 and 9 over the document's k-d tree), as the window, `pcannotate select object
// / complete` and the benchmarks call them. Both only read the dataset and the index cache: the
// window runs them on a worker and selects the answer when it comes back.
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "document/index_cache.h"

namespace pcan::document {

enum class OneClick {
  SmoothSurface,  // grow while the surface stays smooth (a wall, a table top, a seat)
  WholeObject,    // the object standing on its support, the dominant planes about it set aside
};

// The points of the object clicked at point `seed`, sorted, the seed among them.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> objectAt(IndexCache& indexes, std::uint32_t seed, OneClick kind);
// `selected` (sorted) with the points of the other scans on the same surfaces, sorted.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> completedAcrossScans(IndexCache& indexes,
                                                                            const std::vector<std::uint32_t>& selected);

}  // namespace pcan::document
