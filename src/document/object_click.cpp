#include "document/object_click.h"

#include "selection/cluster_selection.h"
#include "selection/object_selection.h"
#include "selection/scan_completion.h"

namespace pcan::document {

core::Result<std::vector<std::uint32_t>> objectAt(IndexCache& indexes, std::uint32_t seed, OneClick kind) {
  const core::Dataset& d = indexes.dataset();
  if (seed >= d.cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "point " + std::to_string(seed) + " is not in the cloud");
  }
  const auto tree = indexes.octree();  // the window's, built at open: no copy of the positions
  if (kind == OneClick::WholeObject) {
    auto r = selection::selectCluster(d.cloud, *tree, seed);
    if (!r) return r.error();
    return std::move(r.value().ids);
  }
  auto curvature = indexes.curvature();
  if (!curvature) return curvature.error();
  selection::SmoothGrowth growth;
  growth.curvature = curvature.value();
  growth.octree = tree.get();
  return selection::selectSmoothRegion(d.cloud, d.maps, *tree, seed, growth);
}

core::Result<std::vector<std::uint32_t>> completedAcrossScans(IndexCache& indexes,
                                                              const std::vector<std::uint32_t>& selected) {
  return selection::completeAcrossScans(indexes.dataset().cloud, *indexes.octree(), selected);
}

}  // namespace pcan::document
