#pragma once
// Global plane detection (issue 6; thesis 3.4.2, 5.5.3): the planes of a whole cloud, or of a
// subset of its points, through CGAL's Efficient RANSAC (Schnabel et al. 2007) or its region
// growing, then refined so that each plane holds its surface's points and only them:
// 1. each plane is refitted to its inliers by least squares, and its noise measured (the median
//    absolute residual);
// 2. coplanar fragments (normals within 2 degrees, offsets within their noise) that touch (a point
//    of one on the other's support, as in step 3) are merged: a wall that a door splits is one
//    wall, two tables at one height stay two planes;
// 3. every point is given to the nearest plane within 4 noise widths (at most epsilon) whose normal
//    agrees with its own (within 60 degrees: normals bend near edges; within 1.5 noise widths any
//    normal), and only where it touches that plane's support (a grid of cluster-epsilon cells over
//    its points), so that distant coplanar clutter stays out;
// 4. planes left with fewer than the minimum points go, the rest are refitted.
// Every plane's normal (refined or not) faces the side most of its points' normals face: toward
// the scanners, for normals oriented toward them (the floor's is (0, 0, 1) on every run).
// Since step 3 assigns every point, RANSAC runs on an even subset of at most a million of them.
// Needs normals. Long: progress and cancel through the sink (cancel is an error).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "core/progress.h"

namespace pcan::segmentation {

enum class PlaneMethod {
  EfficientRansac,  // CGAL's Efficient RANSAC (thesis 3.4.2), cancellable at any time
  RegionGrowing,    // CGAL's region growing over the 12 nearest neighbours (epsilon, the normal
                    // threshold, the minimum size); cancellable only between its steps
};

// Defaults: thesis table 5.1.
struct PlaneDetectionOptions {
  PlaneMethod method = PlaneMethod::EfficientRansac;
  std::optional<double> epsilonM;         // default 1 % of the bounding box diagonal
  std::optional<double> clusterEpsilonM;  // default 1 % of the bounding box diagonal
  double normalThresholdDeg = 25.84;      // cos = 0.9
  std::optional<std::size_t> minPoints;   // default 1 % of the points considered
  double probability = 0.05;
  bool refine = true;                     // steps 1-4 above; false: CGAL's answer as it is
  std::uint32_t randomSeed = 1;
};

struct DetectedPlane {
  Eigen::Vector3d normal;  // unit, global frame, toward the side its inliers' normals face
  double offset = 0;       // normal . x + offset = 0, global frame (metres)
  std::vector<std::uint32_t> inliers;  // sorted point ids
  double noiseM = 0;                   // median absolute distance of the inliers, x 1.4826
};

struct PlaneDetection {
  std::vector<DetectedPlane> planes;  // largest first
  std::size_t considered = 0;          // points looked at
  double epsilonM = 0, clusterEpsilonM = 0;
  std::size_t minPoints = 0;
  [[nodiscard]] double coverage() const;  // share of the considered points on a plane
};

// `subset`: the point ids to look at (sorted or not); empty: every point.
[[nodiscard]] core::Result<PlaneDetection> detectPlanes(const core::PointCloud& cloud,
                                                        std::span<const std::uint32_t> subset,
                                                        const PlaneDetectionOptions& options = {},
                                                        core::ProgressSink* progress = nullptr);

}  // namespace pcan::segmentation
