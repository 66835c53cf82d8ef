#pragma once
// Least-squares plane of a neighbourhood by PCA (thesis 3.5): the normal is the eigenvector of the
// scatter matrix's smallest eigenvalue, the curvature lambda0 / (lambda0 + lambda1 + lambda2), in
// [0, 1/3] (0 on a plane), and lambda0 / (n - 3) estimates the noise variance along the normal.
//
// Sums are taken in double relative to a reference point near the neighbourhood (the query
// point), so that float coordinates far from it cannot cancel.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "core/vec.h"

namespace pcan::spatial {

struct PlaneFit {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float curvature = 0;
  double residualVariance = 0;  // lambda0 / (n - 3), m^2; 0 for n <= 3
  double narrowVariance = 0;    // lambda1 / n, m^2: the spread across the points' narrower extent
  bool valid = false;           // at least 3 points and not all on a line
};

class ScatterAccumulator {
 public:
  explicit ScatterAccumulator(const core::Vec3f& reference) : m_ref(reference.x, reference.y, reference.z) {}

  void add(const core::Vec3f& p) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - m_ref;
    m_sum += d;
    m_xx += d.x() * d.x();
    m_xy += d.x() * d.y();
    m_xz += d.x() * d.z();
    m_yy += d.y() * d.y();
    m_yz += d.y() * d.z();
    m_zz += d.z() * d.z();
    ++m_count;
  }
  [[nodiscard]] int count() const { return m_count; }
  // The points' centroid (the reference when there are none).
  [[nodiscard]] Eigen::Vector3d mean() const { return m_count > 0 ? Eigen::Vector3d(m_ref + m_sum / m_count) : m_ref; }

  [[nodiscard]] PlaneFit fit() const {
    PlaneFit f;
    if (m_count < 3) return f;
    const Eigen::Vector3d mean = m_sum / m_count;
    Eigen::Matrix3d c;
    c << m_xx, m_xy, m_xz, m_xy, m_yy, m_yz, m_xz, m_yz, m_zz;
    c -= m_count * mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(c);  // eigenvalues ascending
    const Eigen::Vector3d lambda = solver.eigenvalues().cwiseMax(0.0);
    const double sum = lambda.sum();
    f.normal = solver.eigenvectors().col(0).cast<float>().normalized();
    f.curvature = sum > 0 ? static_cast<float>(lambda[0] / sum) : 0.0f;
    f.residualVariance = m_count > 3 ? lambda[0] / (m_count - 3) : 0.0;
    f.narrowVariance = lambda[1] / m_count;
    // Collinear points (the second eigenvalue is tiny too) leave the normal undetermined.
    f.valid = lambda[1] > 1e-6 * sum && std::isfinite(f.normal.x());
    return f;
  }

 private:
  Eigen::Vector3d m_ref;
  Eigen::Vector3d m_sum = Eigen::Vector3d::Zero();
  double m_xx = 0, m_xy = 0, m_xz = 0, m_yy = 0, m_yz = 0, m_zz = 0;
  int m_count = 0;
};

}  // namespace pcan::spatial
