#pragma once
// Normal estimation by PCA over the k nearest neighbours (thesis 3.5, issue 3): the normal is the
// eigenvector of the covariance's smallest eigenvalue, the curvature lambda0 / (lambda0 + lambda1 +
// lambda2), in [0, 1/3] (0 on a plane). Each normal is then flipped toward a viewpoint: for points
// from panoramic maps the scanner that saw them (thesis eq. 3.1), otherwise the one given.
//
// Fills cloud.normals and cloud.curvature (replacing what was there). Both cores; progress and
// cancel through the sink; a cancelled run leaves the cloud unchanged.

#include <Eigen/Core>
#include <optional>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "spatial/kd_tree.h"

namespace pcan::spatial {

struct NormalOptions {
  int neighbourCount = 16;  // k, including the point itself; at least 3
  // Unstructured clouds: flip toward this point (global frame, metres). Without it the sign is
  // left as PCA gives it (consistent propagation over a neighbour graph is still to come).
  std::optional<Eigen::Vector3d> viewpoint;
  core::ProgressSink* progress = nullptr;

  [[nodiscard]] core::Status validate() const;
};

// `tree` must be built over dataset.cloud.
[[nodiscard]] core::Status estimateNormals(core::Dataset& dataset, const KdTree& tree,
                                           const NormalOptions& options = {});

}  // namespace pcan::spatial
