#include "selection/overview_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace pcan::selection {

namespace {

constexpr double kFovYDeg = 45;
constexpr double kElevationDeg = 50;      // how steeply the view looks down
constexpr double kCeilingFraction = 0.1;  // of the height, cut above an indoor scan
constexpr double kSmallestExtentM = 0.5;  // a single point or a flat patch still gets a view

bool scannedIndoors(const core::Dataset& d, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double margin = 0.02 * (hi - lo).norm();
  return std::any_of(d.maps.begin(), d.maps.end(), [&](const core::PanoramicMap& m) {
    const Eigen::Vector3d& v = m.viewpoint;
    return v.x() > lo.x() + margin && v.x() < hi.x() - margin && v.y() > lo.y() + margin &&
           v.y() < hi.y() - margin && v.z() > lo.z() && v.z() < hi.z() - margin;
  });
}

}  // namespace

Overview overviewCamera(const core::Dataset& dataset, int width, int height, std::optional<double> maxZ) {
  const core::PointCloud& cloud = dataset.cloud;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (cloud.pointCount() > 0) {
    const auto [l, h] = cloud.localBounds();
    if (l.allFinite() && h.allFinite() && (h - l).minCoeff() >= 0) {
      lo = cloud.origin + l.cast<double>();
      hi = cloud.origin + h.cast<double>();
    }
  }
  Overview o;
  if (!maxZ && scannedIndoors(dataset, lo, hi)) maxZ = hi.z() - kCeilingFraction * (hi.z() - lo.z());
  o.maxZ = maxZ;
  if (maxZ) hi.z() = std::max(lo.z(), std::min(hi.z(), *maxZ));
  // Pad a degenerate box so the view has a size.
  for (int a = 0; a < 3; ++a) {
    const double missing = kSmallestExtentM - (hi[a] - lo[a]);
    if (missing > 0) {
      lo[a] -= missing / 2;
      hi[a] += missing / 2;
    }
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double elevation = kElevationDeg * M_PI / 180, azimuth = -100 * M_PI / 180;  // from the south, a little west
  const Eigen::Vector3d toEye(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                              std::sin(elevation));
  // The nearest distance at which every corner of the box is inside the view, plus a margin.
  const Eigen::Vector3d forward = -toEye;
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double tanY = std::tan(kFovYDeg * M_PI / 360);
  const double tanX = tanY * width / std::max(1, height);
  double distance = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d c(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(), corner & 4 ? hi.z() : lo.z());
    const Eigen::Vector3d q = c - centre;
    distance = std::max({distance, std::abs(q.dot(right)) / tanX + q.dot(toEye), std::abs(q.dot(up)) / tanY + q.dot(toEye)});
  }
  distance *= 1.05;
  const double size = (hi - lo).norm();
  o.camera = Camera::lookingAt(centre + distance * toEye, centre, kFovYDeg, width, height,
                               std::max(1e-3, 0.5 * (distance - size / 2)), distance + 2 * size);
  return o;
}

}  // namespace pcan::selection
