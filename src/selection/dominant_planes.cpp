#include "selection/dominant_planes.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "spatial/plane_fit.h"

namespace pcan::selection {

namespace {

constexpr float kNormalAgreement = 0.94f;  // cos 20 degrees

Eigen::Vector3f vec(const core::Vec3f& p) { return {p.x, p.y, p.z}; }

bool agrees(const LocalPlane& plane, const core::PointCloud& cloud, std::uint32_t id, float distanceM) {
  return std::abs(plane.distance(cloud.positions[id])) <= distanceM &&
         std::abs(plane.normal.dot(vec(cloud.normals[id]))) >= kNormalAgreement;
}

// The least-squares plane of the points (the smallest principal axis through their centroid).
LocalPlane refit(const core::PointCloud& cloud, std::span<const std::uint32_t> ids, const LocalPlane& guess) {
  if (ids.size() < 3) return guess;
  spatial::ScatterAccumulator scatter(cloud.positions[ids.front()]);
  for (std::uint32_t i : ids) scatter.add(cloud.positions[i]);
  const spatial::PlaneFit fit = scatter.fit();
  if (!fit.valid) return guess;
  const Eigen::Vector3f normal = fit.normal.dot(guess.normal) < 0 ? Eigen::Vector3f(-fit.normal) : fit.normal;
  return {normal, -normal.dot(scatter.mean().cast<float>())};
}

// Whether the point's normal points the way the plane's does (normals are oriented to the
// scanners that saw them).
bool faces(const LocalPlane& plane, const core::PointCloud& cloud, std::uint32_t id) {
  return plane.normal.dot(vec(cloud.normals[id])) > 0;
}

// The plane turned the way most of its inliers face.
LocalPlane turnedToMost(const LocalPlane& plane, const core::PointCloud& cloud,
                        std::span<const std::uint32_t> inliers) {
  const auto along =
      std::count_if(inliers.begin(), inliers.end(), [&](std::uint32_t i) { return faces(plane, cloud, i); });
  return 2 * static_cast<std::size_t>(along) < inliers.size() ? LocalPlane{-plane.normal, -plane.offset} : plane;
}

}  // namespace

bool somethingStandsOn(const LocalPlane& plane, const core::PointCloud& cloud, std::span<const std::uint32_t> around,
                       float distanceM) {
  return std::any_of(around.begin(), around.end(), [&](std::uint32_t i) {
    return plane.distance(cloud.positions[i]) > 0.25f * distanceM &&
           std::abs(plane.normal.dot(vec(cloud.normals[i]))) < kNormalAgreement;
  });
}

bool onThePlane(const LocalPlane& plane, const core::PointCloud& cloud, std::span<const std::uint32_t> clicked,
                float distanceM) {
  return !clicked.empty() && agrees(plane, cloud, clicked.front(), distanceM) &&
         !somethingStandsOn(plane, cloud, clicked, distanceM);
}

namespace {

// Whether at most `share` of the points lie beyond `margin` on the plane's less populated side.
bool boundsTheSpace(const LocalPlane& plane, const core::PointCloud& cloud, std::span<const std::uint32_t> ids,
                    float margin, double share) {
  std::size_t above = 0, below = 0;
  for (std::uint32_t i : ids) {
    const float d = plane.distance(cloud.positions[i]);
    above += d > margin;
    below += d < -margin;
  }
  return static_cast<double>(std::min(above, below)) <= share * static_cast<double>(ids.size());
}

}  // namespace

PlanesAround dominantPlanes(const core::PointCloud& cloud, std::span<const std::uint32_t> neighbourhood,
                            std::span<const std::uint32_t> clicked, std::span<const std::uint32_t> reached,
                            const PlaneSearch& o) {
  PlanesAround found;
  std::vector<LocalPlane>& planes = found.bounding;
  if (!cloud.hasNormals() || neighbourhood.size() < 3 || o.maxPlanes <= 0) return found;
  std::mt19937 rng(o.randomSeed);
  // A fixed sample of the neighbourhood stands for it: shares are measured on the sample.
  std::vector<std::uint32_t> sample(neighbourhood.begin(), neighbourhood.end());
  if (sample.size() > o.samples) {
    std::sort(sample.begin(), sample.end());  // the same sample whatever order the ids came in
    std::shuffle(sample.begin(), sample.end(), rng);
    sample.resize(o.samples);
  }
  std::vector<std::uint32_t> left = sample;
  const double total = static_cast<double>(left.size());
  std::vector<std::uint32_t> inliers;
  for (int round = 0; round < o.maxPlanes + 2 && left.size() >= 3; ++round) {
    LocalPlane best{};
    std::size_t bestCount = 0;
    std::uniform_int_distribution<std::size_t> pick(0, left.size() - 1);
    for (std::size_t h = 0; h < o.hypotheses; ++h) {
      const std::uint32_t at = left[pick(rng)];
      Eigen::Vector3f n = vec(cloud.normals[at]);
      if (!(n.squaredNorm() > 0.5f)) continue;
      n.normalize();
      const LocalPlane plane{n, -n.dot(vec(cloud.positions[at]))};
      std::size_t count = 0;
      for (std::uint32_t i : left) count += agrees(plane, cloud, i, o.distanceM);
      if (count > bestCount) bestCount = count, best = plane;
    }
    if (static_cast<double>(bestCount) < o.minShare * total) break;
    inliers.clear();
    for (std::uint32_t i : left) {
      if (agrees(best, cloud, i, o.distanceM)) inliers.push_back(i);
    }
    // Fitted to the face most inliers show: a board seen from both sides shows two faces whose
    // normals agree, sign ignored. A chair's back 3 cm thick, fitted to both faces' points within
    // the plane distance, lay between them tilted 2-4 cm over its height, clicks on the rear face
    // near its top 2-3 cm off it, on its side: the back set aside as the chair's support, 10-40 %
    // of the chair taken (chair 3 on rooms 1 / 7 / 3, 500 x 1000, 2 / 7 / 11 of every third point).
    const LocalPlane turned = turnedToMost(best, cloud, inliers);
    std::erase_if(inliers, [&](std::uint32_t i) { return !faces(turned, cloud, i); });
    const LocalPlane fitted = refit(cloud, inliers, turned);
    std::erase_if(left, [&](std::uint32_t i) { return agrees(fitted, cloud, i, o.distanceM); });
    // The clicked surface stays: the click's neighbours on it, their normals along it (a ring 2 cm
    // from a wall, clicked on its rim, is not on the wall). Planes with points on both sides stay too.
    // A floor or a wall kept floods the room: it stays only with nothing standing on it within
    // the growth's first step (dominantPlanes in the header).
    const bool bounds = boundsTheSpace(fitted, cloud, sample, o.distanceM, o.maxOtherSide);
    if (onThePlane(fitted, cloud, clicked, o.distanceM) &&
        !(bounds && somethingStandsOn(fitted, cloud, reached, o.distanceM))) {
      continue;
    }
    if (!bounds) {
      found.others.push_back(fitted);
      continue;
    }
    planes.push_back(fitted);
    if (static_cast<int>(planes.size()) == o.maxPlanes) break;
  }
  return found;
}

}  // namespace pcan::selection
