#pragma once
// Test helper: the furnished room of the simulator scanned from its first `scans` viewpoints, with
// every point's true instance and class, so selection tests compare against ground truth.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "simulation/plane_recovery.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"

namespace pcan::selection::test {

struct SimulatedRoom {
  simulation::Scene scene = simulation::makeFurnishedRoom(1);
  core::Dataset dataset;
  std::vector<std::uint32_t> instanceOfPoint;
  std::vector<std::string> classOfPoint;
  std::vector<std::string> objectOfPoint;  // "chair 2": the piece its surface belongs to

  SimulatedRoom(int scans, std::uint32_t rows, std::uint32_t cols, bool normals) {
    simulation::ScanSettings s;
    s.rows = rows;
    s.cols = cols;
    auto sim = simulation::simulateScans(scene, simulation::furnishedRoomScanners(scans, 1), s);
    std::map<std::uint32_t, std::string> classOf, objectOf;
    for (const auto& surface : scene.surfaces()) {
      classOf[surface.instanceId] = surface.className;
      objectOf[surface.instanceId] = surface.objectName;
    }
    instanceOfPoint = simulation::pointInstances(sim.value());
    classOfPoint.resize(instanceOfPoint.size());
    objectOfPoint.resize(instanceOfPoint.size());
    for (std::size_t i = 0; i < instanceOfPoint.size(); ++i) {
      classOfPoint[i] = classOf[instanceOfPoint[i]];
      objectOfPoint[i] = objectOf[instanceOfPoint[i]];
    }
    dataset = std::move(sim.value().dataset);
    if (normals) (void)spatial::estimateNormals(dataset, spatial::NormalOptions{});
  }

  // The class a pixel of map k shows ("" for invalid pixels).
  [[nodiscard]] std::string classOfPixel(std::size_t k, std::uint32_t pixel) const {
    const std::int32_t i = dataset.maps[k].pointIndex[pixel];
    return i < 0 ? std::string() : classOfPoint[static_cast<std::size_t>(i)];
  }

  // The pixel of map k showing `className` with the most pixels of that class in its 7 x 7 window:
  // the middle of the class's largest visible patch. Sets `around` to that count (49: a full window).
  [[nodiscard]] std::uint32_t mostCentralPixel(std::size_t k, const std::string& className, int& around) const {
    return mostCentralPixelWhere(k, around, [&](std::uint32_t p) { return classOfPixel(k, p) == className; });
  }

  // The same for the pixels of one true surface (instance id).
  [[nodiscard]] std::uint32_t mostCentralPixelOfInstance(std::size_t k, std::uint32_t instance, int& around) const {
    return mostCentralPixelWhere(k, around, [&](std::uint32_t p) { return instanceOfPixel(k, p) == instance; });
  }

  // The instance a pixel of map k shows (0 for invalid pixels; instances start at 1).
  [[nodiscard]] std::uint32_t instanceOfPixel(std::size_t k, std::uint32_t pixel) const {
    const std::int32_t i = dataset.maps[k].pointIndex[pixel];
    return i < 0 ? 0 : instanceOfPoint[static_cast<std::size_t>(i)];
  }

 // How many pixels of the 7 x 7 window around `pixel` of map k show that instance (49: all).
  [[nodiscard]] int instanceWindowCount(std::size_t k, std::uint32_t pixel, std::uint32_t instance) const {
    return windowCount(k, pixel, [&](std::uint32_t p) { return instanceOfPixel(k, p) == instance; });
  }

 private:
  template <typename Shows>
  [[nodiscard]] int windowCount(std::size_t k, std::uint32_t p, const Shows& shows) const {
    const core::PanoramicMap& m = dataset.maps[k];
    int count = 0;
    for (int dr = -3; dr <= 3; ++dr) {
      for (int dc = -3; dc <= 3; ++dc) {
        const int r = static_cast<int>(p / m.cols) + dr, c = static_cast<int>(p % m.cols) + dc;
        if (r < 0 || c < 0 || r >= static_cast<int>(m.rows) || c >= static_cast<int>(m.cols)) continue;
        count += shows(static_cast<std::uint32_t>(r) * m.cols + static_cast<std::uint32_t>(c));
      }
    }
    return count;
  }

  template <typename Shows>
  [[nodiscard]] std::uint32_t mostCentralPixelWhere(std::size_t k, int& around, const Shows& shows) const {
    std::uint32_t best = 0;
    around = -1;
    for (std::uint32_t p = 0; p < dataset.maps[k].pixelCount(); ++p) {
      if (!shows(p)) continue;
      const int count = windowCount(k, p, shows);
      if (count > around) {
        around = count;
        best = p;
      }
    }
    return best;
  }
};

}  // namespace pcan::selection::test
