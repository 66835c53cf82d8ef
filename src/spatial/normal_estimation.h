#pragma once
// Normal estimation (thesis 3.5, issue 3): a least-squares plane (plane_fit.h) over each point's
// neighbourhood gives its normal and curvature; the normal is then oriented.
//
// Neighbourhoods:
// - Points from panoramic maps (PTX scans): the pixels around the point's own pixel, a window of
//   about `neighbourCount` pixels whose stride grows with the sampling density so that it spans
//   at least the minimum radius; pixels farther than twice that radius in 3D (the other side of a
//   depth jump) are left out. No k-d tree is needed.
// - Other points: the k nearest, or every point within `radius`, from a k-d tree.
// In both, the neighbourhood never spans less than `minimumRadius`: without a floor, k neighbours
// of a dense cloud span less than its noise and the error grows with density (issue 3: 9.8 deg
// median at 5 M points for k = 16). By default the floor is 8x the noise level estimated from the
// data (on scans, per pixel, at least 8x the range noise seen along its surface's normal), so
// noise-free data keeps plain k-nearest neighbourhoods; where the k nearest span less,
// the neighbourhood is every point within the floor. Those balls and radius neighbourhoods are
// thinned evenly to at most `maxNeighbours` points, which keeps the cost bounded.
//
// Orientation: toward the scanner that saw each point (thesis eq. 3.1); for points without one,
// toward `viewpoint` when given, else consistently by propagation over the neighbour graph
// (normal_orientation.h). Fills cloud.normals and cloud.curvature. Both cores; progress and
// cancel through the sink; a cancelled or failed run leaves the cloud unchanged.

#include <Eigen/Core>
#include <optional>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "spatial/kd_tree.h"
#include "spatial/octree.h"

namespace pcan::spatial {

inline constexpr double kAutoRadiusPerNoise = 8.0;

struct NormalOptions {
  int neighbourCount = 16;  // k, including the point itself; at least 3
  // Every point within this radius (metres) instead of the k nearest (k-d tree path only).
  std::optional<double> radius;
  // The neighbourhood's smallest extent, metres; nullopt: kAutoRadiusPerNoise x the estimated
  // noise; 0: none (plain k nearest).
  std::optional<double> minimumRadius;
  int maxNeighbours = 64;
  bool useScanGrid = true;                   // scans: neighbours from the panoramic grid; false: always the k-d tree
  std::optional<Eigen::Vector3d> viewpoint;  // global frame, metres
  bool propagateOrientation = true;          // clouds without scanner or viewpoint
  core::ProgressSink* progress = nullptr;

  [[nodiscard]] core::Status validate() const;
};

enum class NeighbourhoodKind { ScanGrid, KNearest, Radius };
enum class OrientationKind { TowardScanners, TowardViewpoint, Propagated, Unoriented };

struct NormalReport {
  NeighbourhoodKind neighbourhood = NeighbourhoodKind::KNearest;
  OrientationKind orientation = OrientationKind::Unoriented;
  double noiseEstimateM = 0;   // median plane-fit residual of a sample, metres
  double minimumRadiusM = 0;   // the floor used (0: none)
  std::size_t poorFits = 0;    // points with fewer than 3 usable neighbours (normal toward the viewer)
  std::size_t components = 0;  // propagation: separately oriented parts of the neighbour graph
};

// Builds a k-d tree itself when the points need one.
[[nodiscard]] core::Result<NormalReport> estimateNormals(core::Dataset& dataset, const NormalOptions& options = {});
// The same with a caller's k-d tree built over dataset.cloud (reused for other queries).
[[nodiscard]] core::Result<NormalReport> estimateNormals(core::Dataset& dataset, const KdTree& tree,
                                                         const NormalOptions& options = {});

// Only the curvature of every point, over the cloud's octree (no k-d tree, no copy of the
// positions: for a file that gave normals without it, issue 16), by the k-nearest neighbourhoods
// and the noise floor estimateNormals gives points without a scan grid (options.radius: an error).
// Non-finite points get 0. Cancelled through options.progress, between chunks of 262 144 points.
[[nodiscard]] core::Result<core::Array<float>> estimateCurvature(const core::PointCloud& cloud, const Octree& octree,
                                                                 const NormalOptions& options = {});

}  // namespace pcan::spatial
