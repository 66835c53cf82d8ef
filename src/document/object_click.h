#pragma once
// One click on an object, and completing a selection across scans (issue 15; the selection
// module's tools 8 and 9 over the document's octree, issue 16), as the window, `pcannotate select
// object / complete` and the benchmarks call them. Both only read the dataset and the index cache: the
// window runs them on a worker and selects the answer when it comes back.
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "document/index_cache.h"
#include "selection/cluster_selection.h"
#include "selection/object_selection.h"

namespace pcan::document {

enum class OneClick {
  SmoothSurface,  // grow while the surface stays smooth (a wall, a table top, a seat)
  WholeObject,    // the object standing on its support, the dominant planes about it set aside
};

// The points of the object clicked at point `seed`, sorted, the seed among them.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> objectAt(IndexCache& indexes, std::uint32_t seed, OneClick kind);
// The same with the growth's own settings (the command line's --angle, --colour, --gap); the
// cache gives the index, and for the smooth surface the curvature and the octree of `growth`.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> smoothSurfaceAt(IndexCache& indexes, std::uint32_t seed,
                                                                       selection::SmoothGrowth growth);
[[nodiscard]] core::Result<std::vector<std::uint32_t>> wholeObjectAt(IndexCache& indexes, std::uint32_t seed,
                                                                     const selection::ClusterGrowth& growth);
// `selected` (sorted) with the points of the other scans on the same surfaces, sorted.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> completedAcrossScans(IndexCache& indexes,
                                                                            const std::vector<std::uint32_t>& selected);

}  // namespace pcan::document
