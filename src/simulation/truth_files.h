#pragma once
// Ground truth of a simulated scan set (docs/formats.md, "Simulation truth"):
//   truth.json      the scene: each instance's id, class, object, primitive and its parameters in
//                   the global frame, bounds and colour; the scans and the settings used
//   scan_<k>.truth  per scan, little-endian uint32 instance ids, one per pixel in the PTX's point
//                   order (column by column), 0xFFFFFFFF for invalid pixels
// Both written atomically; read back by readTruth / readPixelTruth (tests and the accuracy tools).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/array.h"
#include "core/error.h"
#include "core/primitive.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "simulation/scene.h"

namespace pcan::simulation {

struct TruthInstance {
  std::uint32_t instance = 0;
  std::string className, objectName;
  core::Primitive primitive;
  Eigen::Vector3d boundsMin, boundsMax;
};

struct TruthScan {
  std::string ptxFile;           // relative to the truth folder
  std::uint32_t scanInFile = 0;  // which scan of that file (several with --single-file)
  std::string truthFile;         // relative to the truth folder
  std::uint32_t rows = 0, cols = 0;
  Eigen::Vector3d position;
  double yaw = 0;
};

struct Truth {
  std::uint64_t seed = 0;
  double rangeNoiseM = 0;
  std::vector<TruthScan> scans;
  std::vector<TruthInstance> instances;  // ordered by instance id

  [[nodiscard]] const TruthInstance* find(std::uint32_t instance) const;
};

// What the simulation produced, as the truth files state it.
[[nodiscard]] Truth describeTruth(const Scene& scene, const std::vector<ScannerPose>& poses,
                                  const ScanSettings& settings, const std::vector<TruthScan>& files);

[[nodiscard]] core::Status writeTruthJson(const std::string& path, const Truth& truth);
[[nodiscard]] core::Result<Truth> readTruthJson(const std::string& path);
// The same from text in memory; `name` appears in messages (fuzz target, tests).
[[nodiscard]] core::Result<Truth> parseTruthJson(std::string_view text, const std::string& name);

[[nodiscard]] core::Status writePixelTruth(const std::string& path, const core::Array<std::uint32_t>& instances);
// Fails unless the file holds exactly expectedPixels ids.
[[nodiscard]] core::Result<core::Array<std::uint32_t>> readPixelTruth(const std::string& path,
                                                                      std::uint64_t expectedPixels);

}  // namespace pcan::simulation
