#pragma once
// CGAL's region growing for planes (internal to segmentation; issue 6's second method), compiled
// here alone like efficient_ransac.cpp: from seeds in order of how planar their neighbourhood is,
// regions grow over the k nearest neighbours while a point stays within `distance` of the
// region's least-squares plane and its normal within `angleDeg` of the plane's.

#include <cstdint>
#include <span>
#include <vector>

#include "core/vec.h"

namespace pcan::segmentation::detail {

// Regions of at least minPoints points, as indices into the points given.
void growPlaneRegions(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals, double distance,
                      double angleDeg, std::size_t minPoints, std::size_t neighbours,
                      std::vector<std::vector<std::uint32_t>>& regions);

}  // namespace pcan::segmentation::detail
