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
  auto tree = indexes.kdTreeOrError();
  if (!tree) return tree.error();
  if (kind == OneClick::WholeObject) {
    auto r = selection::selectCluster(d.cloud, *tree.value(), seed);
    if (!r) return r.error();
    return std::move(r.value().ids);
  }
  auto curvature = indexes.curvature();
  if (!curvature) return curvature.error();
  selection::SmoothGrowth growth;
  growth.curvature = curvature.value();
  const auto octree = indexes.builtOctree();  // the window's, built at open
  growth.octree = octree.get();
  return selection::selectSmoothRegion(d.cloud, d.maps, *tree.value(), seed, growth);
}

core::Result<std::vector<std::uint32_t>> completedAcrossScans(IndexCache& indexes,
                                                              const std::vector<std::uint32_t>& selected) {
  auto tree = indexes.kdTreeOrError();
  if (!tree) return tree.error();
  return selection::completeAcrossScans(indexes.dataset().cloud, *tree.value(), selected);
}

}  // namespace pcan::document
