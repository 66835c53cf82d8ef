#pragma once
// A general quadric through a selection (issue 6; thesis 7.2.1), by Taubin's method: the ten
// coefficients c of f(p) = c0 x^2 + c1 y^2 + c2 z^2 + c3 xy + c4 xz + c5 yz + c6 x + c7 y + c8 z
// + c9 minimising sum f(p)^2 / sum |grad f(p)|^2, a generalised eigenproblem (the constant term
// eliminated first, so it is definite). Points are centred and scaled for conditioning; the
// coefficients come back in the global frame, scaled so that |c| = 1. The error per point is
// Taubin's first-order distance |f| / |grad f|.

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

namespace pcan::segmentation {

struct QuadricFit {
  bool found = false;
  std::array<double, 10> coefficients{};  // global frame, order as above
  double meanSquaredErrorM2 = 0;
  std::vector<float> distances;  // per point given
};

[[nodiscard]] QuadricFit fitQuadric(std::span<const Eigen::Vector3d> points);

// Taubin's distance of p to the quadric.
[[nodiscard]] double quadricDistance(const std::array<double, 10>& c, const Eigen::Vector3d& p);

}  // namespace pcan::segmentation
