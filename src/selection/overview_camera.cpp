#include "selection/overview_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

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

// A cloud without scanner positions (a PLY) is a room when its top slab, like its bottom one,
// covers most of its footprint: a ceiling over a floor. An aerial or outdoor cloud's top slab is
// tree crowns and roofs over part of the ground, and is kept.
bool enclosedFromAbove(const core::PointCloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  constexpr int kCells = 48;
  constexpr double kCovered = 0.6;
  const Eigen::Vector3d size = hi - lo;
  if (!(size.x() > 0 && size.y() > 0 && size.z() > 0) || cloud.pointCount() < 100) return false;
  std::vector<std::uint8_t> seen(kCells * kCells, 0);  // bit 0: any point, 1: top slab, 2: bottom slab
  const std::size_t step = std::max<std::size_t>(1, cloud.pointCount() / 400000);
  for (std::size_t i = 0; i < cloud.pointCount(); i += step) {
    const Eigen::Vector3d p = cloud.globalPosition(i);
    if (!p.allFinite()) continue;
    const int cx = std::clamp(static_cast<int>((p.x() - lo.x()) / size.x() * kCells), 0, kCells - 1);
    const int cy = std::clamp(static_cast<int>((p.y() - lo.y()) / size.y() * kCells), 0, kCells - 1);
    const double t = (p.z() - lo.z()) / size.z();
    seen[cy * kCells + cx] |= 1 | (t > 1 - kCeilingFraction ? 2 : 0) | (t < kCeilingFraction ? 4 : 0);
  }
  std::size_t any = 0, top = 0, bottom = 0;
  for (std::uint8_t c : seen) any += (c & 1) != 0, top += (c & 2) != 0, bottom += (c & 4) != 0;
  const auto share = [&](std::size_t n) { return static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(any, 1)); };
  return any > 0 && share(top) >= kCovered && share(bottom) >= kCovered;
}

// At most kFramingSample points spread evenly over the cloud, those inside [lo, hi] (below the
// ceiling cut), and the box's corners when the cloud has no such point.
std::vector<Eigen::Vector3d> framingSample(const core::PointCloud& cloud, const Eigen::Vector3d& lo,
                                           const Eigen::Vector3d& hi) {
  constexpr std::size_t kFramingSample = 100000;
  std::vector<Eigen::Vector3d> sample;
  const std::size_t step = std::max<std::size_t>(1, cloud.pointCount() / kFramingSample);
  for (std::size_t i = 0; i < cloud.pointCount(); i += step) {
    const Eigen::Vector3d p = cloud.globalPosition(i);
    if (p.allFinite() && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) sample.push_back(p);
  }
  if (sample.empty()) {
    for (int corner = 0; corner < 8; ++corner) {
      sample.emplace_back(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(), corner & 4 ? hi.z() : lo.z());
    }
  }
  return sample;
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
  const bool indoors = dataset.maps.empty() ? enclosedFromAbove(cloud, lo, hi) : scannedIndoors(dataset, lo, hi);
  if (!maxZ && indoors) maxZ = hi.z() - kCeilingFraction * (hi.z() - lo.z());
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
  const Eigen::Vector3d forward = -toEye;
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double tanY = std::tan(kFovYDeg * M_PI / 360);
  const double tanX = tanY * width / std::max(1, height);
  // Frame the points themselves (an even sample of them), not the box's corners, so a slanted cloud
  // fills the view; then centre the view on what that saw and frame again.
  const std::vector<Eigen::Vector3d> sample = framingSample(cloud, lo, hi);
  const auto framingDistance = [&](const Eigen::Vector3d& target) {
    double d = 0;
    for (const Eigen::Vector3d& p : sample) {
      const Eigen::Vector3d q = p - target;
      d = std::max({d, std::abs(q.dot(right)) / tanX + q.dot(toEye), std::abs(q.dot(up)) / tanY + q.dot(toEye)});
    }
    return d;
  };
  Eigen::Vector3d target = centre;
  double distance = framingDistance(target);
  double xLo = 1e300, xHi = -1e300, yLo = 1e300, yHi = -1e300;  // tangents of the view's angles
  for (const Eigen::Vector3d& p : sample) {
    const Eigen::Vector3d q = p - target;
    const double depth = distance - q.dot(toEye);
    if (depth <= 0) continue;
    xLo = std::min(xLo, q.dot(right) / depth), xHi = std::max(xHi, q.dot(right) / depth);
    yLo = std::min(yLo, q.dot(up) / depth), yHi = std::max(yHi, q.dot(up) / depth);
  }
  if (xLo <= xHi) {
    target += distance * (0.5 * (xLo + xHi) * right + 0.5 * (yLo + yHi) * up);
    distance = framingDistance(target);
  }
  const double size = (hi - lo).norm();
  distance = std::max(1.05 * distance, 0.25 * size / tanY);  // a single point still has a view
  o.camera = Camera::lookingAt(target + distance * toEye, target, kFovYDeg, width, height,
                               std::max(1e-3, 0.5 * (distance - size / 2)), distance + 2 * size);
  return o;
}

}  // namespace pcan::selection
