#include "simulation/plane_recovery.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace pcan::simulation {

std::vector<std::uint32_t> pointInstances(const SimulatedScans& scans) {
  std::vector<std::uint32_t> out(scans.dataset.cloud.pointCount(), 0);
  for (std::size_t k = 0; k < scans.dataset.maps.size(); ++k) {
    const core::PanoramicMap& m = scans.dataset.maps[k];
    for (std::uint32_t pixel = 0; pixel < m.pixelCount(); ++pixel) {
      if (m.pointIndex[pixel] < 0) continue;
      // Maps are row-major; the simulator's instances come in emission order, column by column.
      out[static_cast<std::size_t>(m.pointIndex[pixel])] = scans.pixelInstances[k][(pixel % m.cols) * m.rows + pixel / m.cols];
    }
  }
  return out;
}

std::vector<PlaneRecovery> scorePlanes(const Scene& scene, std::span<const std::uint32_t> instanceOfPoint,
                                       std::span<const PlaneFound> planes, double minShare) {
  std::map<std::uint32_t, std::size_t> sizes;
  for (std::uint32_t instance : instanceOfPoint) ++sizes[instance];
  std::vector<PlaneRecovery> out;
  const auto n = static_cast<double>(instanceOfPoint.size() - sizes[0]);  // instance 0: no surface, or left out
  for (const auto& [surfaceInstance, size] : sizes) {
    const std::uint32_t instance = surfaceInstance;  // a plain name: clang 14 cannot capture a binding
    if (instance == 0 || instance > scene.surfaces().size()) continue;
    const SceneSurface& s = scene.surfaces()[instance - 1];
    const auto* patch = std::get_if<PlanarPatch>(&s.shape);
    if (!patch || static_cast<double>(size) <= minShare * n) continue;
    PlaneRecovery best{instance, s.objectName, size};
    const Eigen::Vector3d truthNormal = patch->u.cross(patch->v).normalized();
    for (const PlaneFound& p : planes) {
      const auto hits = static_cast<std::size_t>(
          std::count_if(p.inliers.begin(), p.inliers.end(), [&](std::uint32_t i) { return instanceOfPoint[i] == instance; }));
      const double recall = static_cast<double>(hits) / static_cast<double>(size);
      if (recall <= best.recall) continue;
      best.recall = recall;
      best.precision = static_cast<double>(hits) / static_cast<double>(p.inliers.size());
      best.angleDeg = std::acos(std::min(1.0, std::abs(truthNormal.dot(p.normal.normalized())))) * 180 / std::numbers::pi;
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace pcan::simulation
