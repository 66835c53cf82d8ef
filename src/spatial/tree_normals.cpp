// Plane fits over k-d tree neighbourhoods (neighbourhood_normals.h): the k nearest points, or all
// within a radius (thinned evenly to maxNeighbours); where k nearest span less than the minimum
// radius, more of the nearest, up to maxNeighbours.
#include <algorithm>
#include <cmath>
#include <vector>

#include "spatial/neighbourhood_normals.h"
#include "spatial/parallel_blocks.h"
#include "spatial/plane_fit.h"

namespace pcan::spatial::detail {

namespace {

// Every step-th of the found points, so that at most `cap` remain, spread over the whole ball.
template <typename Ids>
PlaneFit fitThinned(const core::PointCloud& cloud, const core::Vec3f& centre, const Ids& found, std::size_t count,
                    std::size_t cap) {
  ScatterAccumulator acc(centre);
  const double step = count > cap ? static_cast<double>(count) / static_cast<double>(cap) : 1.0;
  for (double at = 0; at < static_cast<double>(count); at += step)
    acc.add(cloud.positions[found(static_cast<std::size_t>(at))]);
  return acc.fit();
}

}  // namespace

double noiseFromResiduals(std::vector<double>& residualVariances) {
  if (residualVariances.empty()) return 0;
  const auto middle = residualVariances.begin() + static_cast<std::ptrdiff_t>(residualVariances.size() / 2);
  std::nth_element(residualVariances.begin(), middle, residualVariances.end());
  return std::sqrt(*middle);
}

double estimateTreeNoise(const core::PointCloud& cloud, const KdTree& tree, int neighbourCount) {
  const auto k = static_cast<std::size_t>(std::max(neighbourCount, 8));
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  std::vector<double> residuals;
  const std::size_t every = std::max<std::size_t>(1, cloud.pointCount() / 20000);
  for (std::size_t i = 0; i < cloud.pointCount(); i += every) {
    const core::Vec3f& p = cloud.positions[i];
    const std::size_t found = tree.knn({p.x, p.y, p.z}, k, ids.data(), d.data());
    const PlaneFit f = fitThinned(
        cloud, p, [&](std::size_t j) { return ids[j]; }, found, found);
    if (f.valid) residuals.push_back(f.residualVariance);
  }
  return noiseFromResiduals(residuals);
}

bool fitTreeNormals(const core::PointCloud& cloud, const KdTree& tree, const TreeParameters& parameters,
                    FittedNormals& out, core::ProgressSink* progress) {
  const std::size_t n = cloud.pointCount();
  out.normals.resize(n);
  out.curvature.resize(n);
  out.poorFit.resize(n);
  const auto k = static_cast<std::size_t>(parameters.neighbourCount);
  const auto cap = static_cast<std::size_t>(parameters.maxNeighbours);
  const auto minSquared = static_cast<float>(parameters.minimumRadius * parameters.minimumRadius);
  return forEachBlock(n, 4096, progress, "estimating normals", 0.0, 0.9, [&](std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t> ids(std::max(k, cap));
    std::vector<float> d(std::max(k, cap));
    std::vector<Neighbour> ball;
    std::size_t lastWanted = k;
    for (std::size_t i = begin; i < end; ++i) {
      const core::Vec3f& p = cloud.positions[i];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      PlaneFit fit;
      if (parameters.radius > 0) {
        tree.radius(q, static_cast<float>(parameters.radius), ball, false);
        fit = fitThinned(
            cloud, p, [&](std::size_t j) { return ball[j].id; }, ball.size(), cap);
      } else {
        // Neighbouring points need similar counts, so ask for what the previous point needed: one
        // query instead of two where the floor applies. The count used depends only on the k-th
        // distance, so the result is the same either way.
        std::size_t found = tree.knn(q, std::max(k, lastWanted), ids.data(), d.data());
        std::size_t use = std::min(found, k);
        if (found >= k && d[k - 1] < minSquared && cap > k) {
          const double scale = minSquared / std::max(d[k - 1], 1e-12f);
          use = static_cast<std::size_t>(
              std::min<double>(static_cast<double>(cap), std::ceil(static_cast<double>(k) * scale)));
          if (use > found) found = tree.knn(q, use, ids.data(), d.data());
          use = std::min(use, found);
        }
        lastWanted = use;
        fit = fitThinned(
            cloud, p, [&](std::size_t j) { return ids[j]; }, use, use);
      }
      out.normals[i] = {fit.normal.x(), fit.normal.y(), fit.normal.z()};
      out.curvature[i] = fit.curvature;
      out.poorFit[i] = fit.valid ? 0 : 1;
    }
  });
}

}  // namespace pcan::spatial::detail
