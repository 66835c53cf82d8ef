#pragma once
// How far estimated normals are from the simulator's truth (issue 3): per primitive type, the
// angle between each normal and the analytic surface normal at the point (sign ignored), and the
// fraction of normals that point away from the scanner which saw the point (wrongly flipped).
// Per surface (issue 12): the share of each instance's points within 10 degrees and beyond 60,
// which a per-type median hides (a few thousand wrong normals on one ceiling).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/array.h"
#include "core/point_cloud.h"
#include "simulation/truth_files.h"

namespace pcan::simulation {

struct NormalErrorStats {
  std::string name;  // "plane", ..., or "all"
  std::size_t points = 0;
  double meanDeg = 0, medianDeg = 0, p90Deg = 0;
  double wronglyFlipped = 0;  // fraction in [0, 1]
};

struct NormalAccuracy {
  std::vector<NormalErrorStats> byPrimitive;  // plane, sphere, cylinder, cone, torus (those present)
  NormalErrorStats all;
};

// `cloud` carries the simulated points with scan index, row and col (as read from the PTX set);
// `normals` holds one normal per point in the same order (the cloud's own or another program's).
[[nodiscard]] NormalAccuracy evaluateNormals(const core::PointCloud& cloud, std::span<const core::Vec3f> normals,
                                             const Truth& truth,
                                             const std::vector<core::Array<std::uint32_t>>& pixelInstances);

struct SurfaceNormalStats {
  std::uint32_t instance = 0;  // Truth::find(instance) names it
  std::size_t points = 0;
  double medianDeg = 0;
  double within10Deg = 0;   // fraction in [0, 1] of points within 10 degrees of the truth
  double beyond60Deg = 0;   // fraction beyond 60 degrees
};

// One entry per instance that has points, ordered by instance id; inputs as evaluateNormals.
[[nodiscard]] std::vector<SurfaceNormalStats> evaluateNormalsBySurface(
    const core::PointCloud& cloud, std::span<const core::Vec3f> normals, const Truth& truth,
    const std::vector<core::Array<std::uint32_t>>& pixelInstances);

// Loads truth.json and every scan_<k>.truth of a `pcannotate simulate` folder.
struct TruthSet {
  Truth truth;
  std::vector<core::Array<std::uint32_t>> pixelInstances;
};
[[nodiscard]] core::Result<TruthSet> readTruthSet(const std::string& folder);

}  // namespace pcan::simulation
