#pragma once
// The one place CGAL's Efficient RANSAC is compiled (internal to segmentation): its templates take
// most of a minute to build, so every caller goes through this plain interface.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/primitive.h"
#include "core/vec.h"

namespace pcan::segmentation::detail {

struct RansacParameters {
  double epsilon = 0, clusterEpsilon = 0, normalThreshold = 0.9, probability = 0.05;
  std::size_t minPoints = 0;
  std::uint32_t randomSeed = 1;
};

struct RansacShape {
  core::Primitive primitive;  // in the frame of the points given; plane and axis directions unit
  std::vector<std::uint32_t> members;  // indices into the points given
};

// The shapes of the given types (each a factory of Efficient RANSAC) in detection order. False
// when `keepGoing` (called with the fraction done) stopped it.
bool detectRansacShapes(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals,
                        std::span<const core::PrimitiveType> types, const RansacParameters& parameters,
                        const std::function<bool(double)>& keepGoing, std::vector<RansacShape>& shapes);

}  // namespace pcan::segmentation::detail
