#include "segmentation/quadric_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

namespace pcan::segmentation {

namespace {

// The nine non-constant monomials at u, and their gradients (3 x 9).
Eigen::Matrix<double, 9, 1> monomials(const Eigen::Vector3d& u) {
  Eigen::Matrix<double, 9, 1> v;
  v << u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), u.x() * u.y(), u.x() * u.z(), u.y() * u.z(), u.x(), u.y(), u.z();
  return v;
}

Eigen::Matrix<double, 3, 9> gradients(const Eigen::Vector3d& u) {
  Eigen::Matrix<double, 3, 9> g;
  g << 2 * u.x(), 0, 0, u.y(), u.z(), 0, 1, 0, 0,  //
      0, 2 * u.y(), 0, u.x(), 0, u.z(), 0, 1, 0,   //
      0, 0, 2 * u.z(), 0, u.x(), u.y(), 0, 0, 1;
  return g;
}

}  // namespace

double quadricDistance(const std::array<double, 10>& c, const Eigen::Vector3d& p) {
  const double x = p.x(), y = p.y(), z = p.z();
  const double f = c[0] * x * x + c[1] * y * y + c[2] * z * z + c[3] * x * y + c[4] * x * z + c[5] * y * z + c[6] * x +
                   c[7] * y + c[8] * z + c[9];
  const Eigen::Vector3d g(2 * c[0] * x + c[3] * y + c[4] * z + c[6], 2 * c[1] * y + c[3] * x + c[5] * z + c[7],
                          2 * c[2] * z + c[4] * x + c[5] * y + c[8]);
  const double n = g.norm();
  return n > 0 ? std::abs(f) / n : std::abs(f);
}

QuadricFit fitQuadric(std::span<const Eigen::Vector3d> points) {
  QuadricFit fit;
  if (points.size() < 10) return fit;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  double scale = 0;
  for (const auto& p : points) scale += (p - centre).norm();
  scale /= static_cast<double>(points.size());
  if (!(scale > 0)) return fit;
  // M = sum [v; 1][v; 1]^T split into blocks; N = sum G^T G over the nine non-constant terms.
  Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Zero(), n = m;
  Eigen::Matrix<double, 9, 1> sumV = Eigen::Matrix<double, 9, 1>::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d u = (p - centre) / scale;
    const auto v = monomials(u);
    const auto g = gradients(u);
    m += v * v.transpose();
    n += g.transpose() * g;
    sumV += v;
  }
  const double count = static_cast<double>(points.size());
  const Eigen::Matrix<double, 9, 9> reduced = m - sumV * sumV.transpose() / count;  // the constant eliminated
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> solver(reduced, n);
  if (solver.info() != Eigen::Success) return fit;
  const Eigen::Matrix<double, 9, 1> a = solver.eigenvectors().col(0);
  const double d = -sumV.dot(a) / count;
  // Back to the global frame: u = (p - centre) / scale.
  Eigen::Matrix3d A;
  A << a[0], a[3] / 2, a[4] / 2, a[3] / 2, a[1], a[5] / 2, a[4] / 2, a[5] / 2, a[2];
  const Eigen::Vector3d b(a[6], a[7], a[8]);
  const Eigen::Matrix3d Ag = A / (scale * scale);
  const Eigen::Vector3d bg = -2 * A * centre / (scale * scale) + b / scale;
  const double dg = centre.dot(A * centre) / (scale * scale) - b.dot(centre) / scale + d;
  std::array<double, 10> c{Ag(0, 0), Ag(1, 1), Ag(2, 2), 2 * Ag(0, 1), 2 * Ag(0, 2), 2 * Ag(1, 2),
                           bg.x(),   bg.y(),   bg.z(),   dg};
  double norm = 0;
  for (double x : c) norm += x * x;
  norm = std::sqrt(norm);
  if (!(norm > 0) || !std::isfinite(norm)) return fit;
  for (double& x : c) x /= norm;
  fit.found = true;
  fit.coefficients = c;
  double sum = 0;
  for (const auto& p : points) {
    const double e = quadricDistance(c, p);
    fit.distances.push_back(static_cast<float>(e));
    sum += e * e;
  }
  fit.meanSquaredErrorM2 = sum / count;
  return fit;
}

}  // namespace pcan::segmentation
