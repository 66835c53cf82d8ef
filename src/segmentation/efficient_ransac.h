#pragma once
// The one place CGAL's Efficient RANSAC is compiled (internal to segmentation): its templates take
// most of a minute to build, so every caller goes through this plain interface.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "core/vec.h"

namespace pcan::segmentation::detail {

struct RansacParameters {
  double epsilon = 0, clusterEpsilon = 0, normalThreshold = 0.9, probability = 0.05;
  std::size_t minPoints = 0;
  std::uint32_t randomSeed = 1;
};

struct RansacPlane {
  Eigen::Vector3d normal;  // unit, in the frame of the points given
  double offset = 0;
  std::vector<std::uint32_t> members;  // indices into the points given
};

// Planes of points (with their normals) in detection order; nullopt-like false from `keepGoing`
// (called with the fraction done) stops it, and the function returns false.
bool detectRansacPlanes(std::span<const core::Vec3f> points, std::span<const core::Vec3f> normals,
                        const RansacParameters& parameters, const std::function<bool(double)>& keepGoing,
                        std::vector<RansacPlane>& planes);

}  // namespace pcan::segmentation::detail
