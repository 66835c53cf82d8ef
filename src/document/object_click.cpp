#include "document/object_click.h"

#include "selection/scan_completion.h"

namespace pcan::document {

namespace {

// The octree the tools grow over (the window's, built at open: no copy of the positions), or why not.
core::Result<std::shared_ptr<const spatial::Octree>> octreeOf(IndexCache& indexes) {
  auto tree = indexes.octree();
  if (!tree) return core::makeError(core::ErrorCode::IoFailure, "the octree could not be built");
  return tree;
}

}  // namespace

core::Result<std::vector<std::uint32_t>> smoothSurfaceAt(IndexCache& indexes, std::uint32_t seed,
                                                         selection::SmoothGrowth growth) {
  auto tree = octreeOf(indexes);
  if (!tree) return tree.error();
  auto curvature = indexes.curvature();  // the file's, or estimated when it gave normals only
  if (!curvature) return curvature.error();
  growth.curvature = curvature.value();
  growth.octree = tree.value().get();
  return selection::selectSmoothRegion(indexes.dataset().cloud, indexes.dataset().maps, *tree.value(), seed, growth);
}

core::Result<std::vector<std::uint32_t>> wholeObjectAt(IndexCache& indexes, std::uint32_t seed,
                                                       const selection::ClusterGrowth& growth) {
  auto tree = octreeOf(indexes);
  if (!tree) return tree.error();
  auto r = selection::selectCluster(indexes.dataset().cloud, *tree.value(), seed, growth);
  if (!r) return r.error();
  return std::move(r.value().ids);
}

core::Result<std::vector<std::uint32_t>> objectAt(IndexCache& indexes, std::uint32_t seed, OneClick kind) {
  if (seed >= indexes.dataset().cloud.pointCount()) {
    return core::makeError(core::ErrorCode::InvalidArgument, "point " + std::to_string(seed) + " is not in the cloud");
  }
  return kind == OneClick::WholeObject ? wholeObjectAt(indexes, seed, {}) : smoothSurfaceAt(indexes, seed, {});
}

core::Result<std::vector<std::uint32_t>> completedAcrossScans(IndexCache& indexes,
                                                              const std::vector<std::uint32_t>& selected) {
  auto tree = octreeOf(indexes);
  if (!tree) return tree.error();
  return selection::completeAcrossScans(indexes.dataset().cloud, *tree.value(), selected);
}

}  // namespace pcan::document
