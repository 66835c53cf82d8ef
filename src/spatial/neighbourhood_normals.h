#pragma once
// The two ways normal_estimation.cpp fits planes (internal to the spatial module): over the
// panoramic grid of scans, and over k-d tree neighbourhoods. Each also estimates the noise level
// from a sample of small neighbourhoods (median plane-fit residual).

#include <cstddef>
#include <span>
#include <vector>

#include "core/array.h"
#include "core/dataset.h"
#include "core/progress.h"
#include "spatial/kd_tree.h"
#include "spatial/octree.h"

namespace pcan::spatial::detail {

struct FittedNormals {
  core::Array<core::Vec3f> normals;  // unoriented
  core::Array<float> curvature;
  core::Array<std::uint8_t> poorFit;  // 1 where fewer than 3 usable neighbours (normal left +z)
};

struct GridParameters {
  int halfWindow = 3;        // (2h + 1)^2 candidate pixels, at most 5
  std::size_t nearest = 16;  // the nearest candidates fitted (all within minimumRadius if more)
  double minimumRadius = 0;
  double rangeNoiseM = 0;  // > 0: edge-preserving windows where the centred fit is poor (grid_normals.cpp)
  // > 0: a pixel's floor is at least this times the range noise seen along its surface's normal.
  double radiusPerRangeNoise = 0;
};

// The noise level from sampled plane-fit residual variances: the square root of their median.
[[nodiscard]] double noiseFromResiduals(std::vector<double>& residualVariances);

[[nodiscard]] double estimateGridNoise(const core::Dataset& dataset);
// The noise along the beams: the same residuals of fits facing their beam, divided by the cosine.
[[nodiscard]] double estimateGridRangeNoise(const core::Dataset& dataset);
// false when cancelled.
[[nodiscard]] bool fitGridNormals(const core::Dataset& dataset, const GridParameters& parameters, FittedNormals& out,
                                  core::ProgressSink* progress);

struct TreeParameters {
  int neighbourCount = 16;
  double radius = 0;  // > 0: radius neighbourhoods instead of k nearest
  double minimumRadius = 0;
  int maxNeighbours = 64;
};

// Refits the points marked 1 in `refit` over a k-d tree of the points near them: those inside the
// bounding box of each scan's marked points, grown by marginM, from every scan, except those
// marked 2 (whose fit the caller copies from a nearby point). Used where the scan grid's window
// degenerates (near the poles). Leaves the other points' entries as they are.
void refitOverTree(const core::PointCloud& cloud, std::span<const std::uint8_t> refit, const TreeParameters& parameters,
                   double marginM, FittedNormals& out);

[[nodiscard]] double estimateTreeNoise(const core::PointCloud& cloud, const NeighbourIndex& tree, int neighbourCount);
[[nodiscard]] bool fitTreeNormals(const core::PointCloud& cloud, const KdTree& tree, const TreeParameters& parameters,
                                  FittedNormals& out, core::ProgressSink* progress);
// The curvature of the same neighbourhoods from the octree (no copy of the positions: each leaf's
// surroundings are gathered while its points are fitted); non-finite points get 0. False when
// cancelled.
[[nodiscard]] bool fitOctreeCurvature(const core::PointCloud& cloud, const Octree& octree,
                                      const TreeParameters& parameters, core::Array<float>& curvature,
                                      core::ProgressSink* progress);

}  // namespace pcan::spatial::detail
