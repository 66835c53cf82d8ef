#include "spatial/normal_estimation.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <vector>

namespace pcan::spatial {

core::Status NormalOptions::validate() const {
  if (neighbourCount < 3) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "normals need at least 3 neighbours, got " + std::to_string(neighbourCount));
  }
  return {};
}

namespace {

struct PlaneFit {
  Eigen::Vector3f normal;
  float curvature;
};

// PCA of the neighbours, centred on their mean (in double: float sums of nearby points cancel).
PlaneFit fitPlane(const core::PointCloud& cloud, const std::uint32_t* ids, std::size_t count) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const auto& p = cloud.positions[ids[k]];
    mean += Eigen::Vector3d(p.x, p.y, p.z);
  }
  mean /= static_cast<double>(count);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const auto& p = cloud.positions[ids[k]];
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    cov.noalias() += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);  // eigenvalues ascending
  const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
  const double sum = lambda.sum();
  return {solver.eigenvectors().col(0).cast<float>().normalized(),
          sum > 0 ? static_cast<float>(lambda[0] / sum) : 0.0f};
}

}  // namespace

core::Status estimateNormals(core::Dataset& dataset, const KdTree& tree, const NormalOptions& options) {
  if (auto s = options.validate(); !s) return s;
  core::PointCloud& cloud = dataset.cloud;
  const std::size_t n = cloud.pointCount();
  if (tree.pointCount() != n) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the k-d tree was built over another cloud");
  }
  // Viewpoints in the cloud's local frame: one per map, or the caller's.
  std::vector<Eigen::Vector3f> scanners;
  for (const auto& m : dataset.maps) scanners.push_back((m.viewpoint - cloud.origin).cast<float>());
  const bool byScanner = cloud.hasScanGrid() && !scanners.empty();
  const std::optional<Eigen::Vector3f> fixedView =
      options.viewpoint ? std::optional<Eigen::Vector3f>((*options.viewpoint - cloud.origin).cast<float>())
                        : std::nullopt;

  core::Array<core::Vec3f> normals(n);
  core::Array<float> curvature(n);
  const auto k = static_cast<std::size_t>(options.neighbourCount);
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    if (cancelled.load(std::memory_order_relaxed)) return;
    std::vector<std::uint32_t> ids(k);
    std::vector<float> d(k);
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      const auto& p = cloud.positions[i];
      const Eigen::Vector3f q(p.x, p.y, p.z);
      const std::size_t found = tree.knn(q, k, ids.data(), d.data());
      PlaneFit fit = found >= 3 ? fitPlane(cloud, ids.data(), found) : PlaneFit{Eigen::Vector3f::UnitZ(), 0.0f};
      const Eigen::Vector3f* view = byScanner ? &scanners[cloud.scanIndex[i]] : (fixedView ? &*fixedView : nullptr);
      if (view && fit.normal.dot(*view - q) < 0) fit.normal = -fit.normal;
      normals[i] = {fit.normal.x(), fit.normal.y(), fit.normal.z()};
      curvature[i] = fit.curvature;
    }
    const std::size_t finished = done.fetch_add(1) + 1;
    if (options.progress && finished % 16 == 0) {
      core::reportProgress(options.progress, static_cast<double>(finished) / static_cast<double>(blocks),
                           "estimating normals");
      if (core::cancelRequested(options.progress)) cancelled = true;
    }
  });
  if (cancelled) return core::makeError(core::ErrorCode::Cancelled, "normal estimation cancelled");
  cloud.normals = std::move(normals);
  cloud.curvature = std::move(curvature);
  return {};
}

}  // namespace pcan::spatial
