#pragma once
// Scan simulator (issue 3): ray-casts a Scene from scanner poses on a panoramic grid, the way a
// terrestrial laser scanner does, and keeps the ground truth of every pixel.
//
// Grid: rows = elevation from elevationMin (row 0) to elevationMax, cols = azimuth over a full
// turn from the scan's local +x, counter-clockwise. Pixels are emitted column by column, rows
// within a column, which is PTX's order; point ids follow it. A pixel is invalid when its ray
// leaves the scene (windows, door), exceeds the maximum range or grazes a surface too flatly to
// return (|cos incidence| < minIncidenceCos). Ranges get Gaussian noise of rangeNoise metres; the
// intensity follows reflectivity and the incidence angle, colours the surface's with a little
// noise. Every random draw is a hash of (seed, scan, pixel): the result does not depend on thread
// count or order.

#include <cstdint>
#include <numbers>
#include <vector>

#include "core/array.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "simulation/room_scene.h"
#include "simulation/scene.h"

namespace pcan::simulation {

inline constexpr std::uint32_t kNoInstance = 0xFFFFFFFFu;

struct ScanSettings {
  std::uint32_t rows = 1000;
  std::uint32_t cols = 2000;
  double elevationMinRad = -60.0 * std::numbers::pi / 180.0;  // below: the tripod
  double elevationMaxRad = 90.0 * std::numbers::pi / 180.0;
  double rangeNoiseM = 0.003;  // standard deviation along the ray
  double maxRangeM = 30.0;
  double minIncidenceCos = 0.02;
  std::uint64_t seed = 1;
  core::ProgressSink* progress = nullptr;

  [[nodiscard]] core::Status validate() const;
};

struct SimulatedScans {
  // One PanoramicMap per pose (registration = pose), the valid points in the cloud, with scan
  // index, row, col, colours, intensity; no normals (estimating them is the point).
  core::Dataset dataset;
  // Per scan, the instance id (SceneSurface::instanceId) of every pixel in emission order
  // (k = col * rows + row), kNoInstance for invalid pixels.
  std::vector<core::Array<std::uint32_t>> pixelInstances;
};

[[nodiscard]] core::Result<SimulatedScans> simulateScans(const Scene& scene, const std::vector<ScannerPose>& poses,
                                                         const ScanSettings& settings);

// The 4x4 scan-to-global transform of a pose (rotation about +z, then translation).
[[nodiscard]] Eigen::Matrix4d registrationOf(const ScannerPose& pose);

}  // namespace pcan::simulation
