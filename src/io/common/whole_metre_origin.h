#pragma once
// The double origin a reader stores float offsets from (core/point_cloud.h): a point more than
// 1 km from zero, rounded to whole metres; zero for one nearer (a float from zero keeps a tenth of
// a millimetre there) or not finite.

#include <Eigen/Core>

namespace pcan::io {

inline Eigen::Vector3d wholeMetreOrigin(const Eigen::Vector3d& p) {
  constexpr double kFar = 1000.0;
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() <= kFar) return Eigen::Vector3d::Zero();
  return p.array().round().matrix();
}

}  // namespace pcan::io
