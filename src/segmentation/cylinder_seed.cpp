#include "segmentation/cylinder_seed.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "segmentation/primitive_refit.h"

namespace pcan::segmentation::detail {

PrincipalSpread principalSpread(std::span<const Eigen::Vector3d> points) {
  PrincipalSpread s;
  for (const auto& p : points) s.centroid += p;
  s.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : points) c += (p - s.centroid) * (p - s.centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(c / static_cast<double>(points.size()));
  s.axes = solver.eigenvectors();
  s.variancesM2 = solver.eigenvalues().cwiseMax(0.0);
  return s;
}

std::optional<core::Primitive> seedCylinder(std::span<const Eigen::Vector3d> points) {
  if (points.size() < 10) return std::nullopt;
  const PrincipalSpread s = principalSpread(points);
  const Eigen::Vector3d axis = s.axes.col(2), u = s.axes.col(1), v = s.axes.col(0);
  // Kasa: x^2 + y^2 = 2 a x + 2 b y + c is linear in (a, b, c); r^2 = c + a^2 + b^2.
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const double scale = std::sqrt(s.variancesM2[1]) + 1e-12;  // conditioning
  for (const auto& p : points) {
    const double x = (p - s.centroid).dot(u) / scale, y = (p - s.centroid).dot(v) / scale;
    const Eigen::Vector3d row(2 * x, 2 * y, 1);
    gram += row * row.transpose();
    rhs += row * (x * x + y * y);
  }
  const Eigen::LDLT<Eigen::Matrix3d> solver(gram);
  if (solver.info() != Eigen::Success || solver.rcond() < 1e-12) return std::nullopt;
  const Eigen::Vector3d abc = solver.solve(rhs);
  const double r2 = abc[2] + abc[0] * abc[0] + abc[1] * abc[1];
  if (!(r2 > 0) || !std::isfinite(r2)) return std::nullopt;
  const Eigen::Vector3d at = s.centroid + scale * (abc[0] * u + abc[1] * v);
  core::Primitive start;
  start.type = core::PrimitiveType::Cylinder;
  start.parameters = {at.x(), at.y(), at.z(), axis.x(), axis.y(), axis.z(), scale * std::sqrt(r2)};
  return refitPrimitive(start, points);
}

}  // namespace pcan::segmentation::detail
