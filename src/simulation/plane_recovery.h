#pragma once
// How well detected planes recover the planar surfaces of a simulated scene (issue 6's quality
// check, for tests and benchmarks): per point the instance it shows, and for every planar
// surface holding more than minShare of the points, the detected plane holding most of it, with
// its precision, recall and the angle between the normals.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "simulation/scan_simulator.h"
#include "simulation/scene.h"

namespace pcan::simulation {

// The instance id each point of `scans.dataset` shows. Instance 0 means none: scorePlanes leaves
// such points out (set the ids of points outside a subset to 0 to score a subset).
[[nodiscard]] std::vector<std::uint32_t> pointInstances(const SimulatedScans& scans);

struct PlaneFound {
  Eigen::Vector3d normal;
  std::span<const std::uint32_t> inliers;  // point ids
};

struct PlaneRecovery {
  std::uint32_t instance = 0;
  std::string name;  // "wall 3"
  std::size_t truthPoints = 0;
  double precision = 0, recall = 0, angleDeg = 180;  // 0, 0, 180 when no plane holds any of it
};

[[nodiscard]] std::vector<PlaneRecovery> scorePlanes(const Scene& scene, std::span<const std::uint32_t> instanceOfPoint,
                                                     std::span<const PlaneFound> planes, double minShare = 0.01);

}  // namespace pcan::simulation
