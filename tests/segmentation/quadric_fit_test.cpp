#include "segmentation/quadric_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace pcan::segmentation {
namespace {

// An ellipsoid (x/2)^2 + (y/1)^2 + (z/0.5)^2 = 1 about (100, 200, 3), sampled with 1 mm noise:
// its quadric, normalised, against the known one (up to sign), and the noise as the error.
TEST(QuadricFit, RecoversAnEllipsoidFarFromTheOrigin) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.001);
  const Eigen::Vector3d c(100, 200, 3);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5000; ++i) {
    const double theta = std::acos(2 * u(rng) - 1), phi = 2 * std::numbers::pi * u(rng);
    Eigen::Vector3d p(2 * std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), 0.5 * std::cos(theta));
    points.push_back(c + p + noise(rng) * p.normalized());
  }
  const QuadricFit f = fitQuadric(points);
  ASSERT_TRUE(f.found);
  // Expected: x^2/4 + y^2 + 4 z^2 - 2 (x cx/4 + y cy + 4 z cz) + (cx^2/4 + cy^2 + 4 cz^2 - 1).
  std::array<double, 10> e{0.25, 1, 4, 0, 0, 0, -2 * c.x() / 4, -2 * c.y(), -2 * 4 * c.z(),
                           c.x() * c.x() / 4 + c.y() * c.y() + 4 * c.z() * c.z() - 1};
  double norm = 0;
  for (double x : e) norm += x * x;
  norm = std::sqrt(norm);
  const double sign = f.coefficients[0] * e[0] > 0 ? 1 : -1;
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(sign * f.coefficients[static_cast<std::size_t>(k)], e[static_cast<std::size_t>(k)] / norm,
                2e-3 * std::max(std::abs(e[static_cast<std::size_t>(k)]), 0.25) / norm)  // 0.25: the smallest term
        << k;
  }
  EXPECT_NEAR(std::sqrt(f.meanSquaredErrorM2), 0.001, 0.0003);
  EXPECT_FALSE(fitQuadric(std::vector<Eigen::Vector3d>(5, c)).found);
}

}  // namespace
}  // namespace pcan::segmentation
