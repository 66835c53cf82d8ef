#pragma once
// User-supervised local fitting (issue 6; thesis 5.5.3): which primitive a user's selection is.
//
// For each of plane, sphere, cylinder, cone and torus, Efficient RANSAC restricted to that shape
// runs `runs` times (different seeds); the run whose largest shape covers most of the selection
// is kept. Each type reports its coverage (inliers / selection), the mean squared distance of its
// inliers to the surface, its parameters and every selected point's distance (for colouring).
// Recommended: among the types covering at least minCoverage and at least 60 % of the best
// coverage, the simplest (in the order above) whose error is within 10 % of the lowest: a torus
// can imitate a cylinder, but the cylinder is the answer.
//
// Parameters default from the selection itself, not from the whole cloud (thesis 7.1 found CGAL's
// global defaults poor on a rough selection): the noise is measured (over a sample of points,
// the residual of each from a quadric fitted to its 10, and its 16, nearest, corrected for the
// fit's leverage: median x 1.4826, the smaller of the two scales; a plane's residual would hold
// the curvature of a small part too, 16 mm on a ring 5 cm thick against 3 mm of noise) and
// epsilon is 3 noise widths (at least 0.2 % of the selection's size), the cluster epsilon 4
// point spacings, the minimum 10 % of the selected points. After RANSAC each shape is refitted
// by least squares and its inliers are the points within epsilon of it, whatever their
// estimated normals (wrong by 30 degrees and more on parts a few point spacings across). A general quadric (quadric_fit.h) is fitted to the whole selection as a sixth
// option. Needs normals.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "core/primitive.h"
#include "core/progress.h"
#include "segmentation/quadric_fit.h"

namespace pcan::segmentation {

struct FitOptions {
  std::optional<double> epsilonM, clusterEpsilonM;
  double normalThresholdDeg = 25.84;
  std::optional<std::size_t> minPoints;
  double probability = 0.01;
  int runs = 3;
  double minCoverage = 0.3;
  std::uint32_t randomSeed = 1;
};

struct ShapeFit {
  core::PrimitiveType type = core::PrimitiveType::Plane;
  bool found = false;
  core::Primitive primitive;             // global frame
  std::vector<std::uint32_t> inliers;    // sorted point ids
  double coverage = 0;                   // inliers / selected points
  double meanSquaredErrorM2 = 0;         // of the inliers
  std::vector<float> distances;          // |distance| of every selected point, in selection order
};

struct FitReport {
  std::vector<std::uint32_t> selection;  // sorted, what `distances` follow
  std::vector<ShapeFit> fits;            // plane, sphere, cylinder, cone, torus
  std::optional<core::PrimitiveType> recommended;
  QuadricFit quadric;  // the sixth option, over the whole selection (not recommended: it fits clutter too)
  double epsilonM = 0, clusterEpsilonM = 0, noiseM = 0;
  std::size_t minPoints = 0;
  [[nodiscard]] const ShapeFit* fit(core::PrimitiveType type) const;
};

[[nodiscard]] core::Result<FitReport> fitShapes(const core::PointCloud& cloud, std::span<const std::uint32_t> selection,
                                                const FitOptions& options = {}, core::ProgressSink* progress = nullptr);

}  // namespace pcan::segmentation
