#include "segmentation/primitive_refit.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "core/primitive_geometry.h"

namespace pcan::segmentation::detail {

namespace {

// Unit axes and the cylinder's axis point at the foot of the centroid: the same surface, with
// the directions the distances do not depend on taken out.
void normalise(core::Primitive& p, const Eigen::Vector3d& centroid) {
  auto& q = p.parameters;
  if (p.type == core::PrimitiveType::Plane || p.type == core::PrimitiveType::Sphere) return;
  Eigen::Vector3d a(q[3], q[4], q[5]);
  if (a.norm() > 0) a.normalize();
  q[3] = a.x(), q[4] = a.y(), q[5] = a.z();
  if (p.type == core::PrimitiveType::Cylinder) {
    const Eigen::Vector3d at(q[0], q[1], q[2]);
    const Eigen::Vector3d foot = at + (centroid - at).dot(a) * a;
    q[0] = foot.x(), q[1] = foot.y(), q[2] = foot.z();
  }
  if (p.type == core::PrimitiveType::Torus && q[6] > q[7]) std::swap(q[6], q[7]);  // minor <= major
}

core::Primitive fitPlane(const core::Primitive& start, std::span<const Eigen::Vector3d> points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : points) c += (p - mean) * (p - mean).transpose();
  Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvectors().col(0);
  if (n.dot(Eigen::Vector3d(start.parameters[0], start.parameters[1], start.parameters[2])) < 0) n = -n;
  core::Primitive out = start;
  out.parameters = {n.x(), n.y(), n.z(), -n.dot(mean)};
  return out;
}

}  // namespace

double meanSquaredDistance(const core::Primitive& primitive, std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return 0;
  double sum = 0;
  for (const auto& p : points) {
    const double d = core::primitiveSignedDistance(primitive, p);
    sum += d * d;
  }
  return sum / static_cast<double>(points.size());
}

core::Primitive refitPrimitive(const core::Primitive& start, std::span<const Eigen::Vector3d> points, int iterations) {
  if (points.size() < 10) return start;
  if (start.type == core::PrimitiveType::Plane) return fitPlane(start, points);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  const int count = core::primitiveParameterCount(start.type);
  core::Primitive best = start;
  normalise(best, centroid);
  double cost = meanSquaredDistance(best, points);
  double lambda = 1e-3;
  std::vector<double> residual(points.size());
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(points.size()), count);
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < points.size(); ++i) residual[i] = core::primitiveSignedDistance(best, points[i]);
    for (int k = 0; k < count; ++k) {  // central differences, one parameter at a time
      core::Primitive plus = best, minus = best;
      const double h = 1e-6 * std::max(1.0, std::abs(best.parameters[static_cast<std::size_t>(k)]));
      plus.parameters[static_cast<std::size_t>(k)] += h;
      minus.parameters[static_cast<std::size_t>(k)] -= h;
      for (std::size_t i = 0; i < points.size(); ++i) {
        jacobian(static_cast<Eigen::Index>(i), k) =
            (core::primitiveSignedDistance(plus, points[i]) - core::primitiveSignedDistance(minus, points[i])) / (2 * h);
      }
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * Eigen::Map<const Eigen::VectorXd>(residual.data(), static_cast<Eigen::Index>(residual.size()));
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::MatrixXd damped = normal;
      for (int k = 0; k < count; ++k) damped(k, k) += lambda * std::max(normal(k, k), 1e-12);
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      if (!step.allFinite()) break;
      core::Primitive trial = best;
      for (int k = 0; k < count; ++k) trial.parameters[static_cast<std::size_t>(k)] += step[k];
      normalise(trial, centroid);
      const double trialCost = meanSquaredDistance(trial, points);
      if (trialCost < cost) {
        const bool converged = cost - trialCost < 1e-12 * std::max(cost, 1e-12);
        best = trial;
        cost = trialCost;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        if (converged) return best;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  return best;
}

}  // namespace pcan::segmentation::detail
