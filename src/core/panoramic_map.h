#pragma once
// PanoramicMap: one scan as a 2D grid of pixels (thesis 4.2.2), rows = elevation, cols = azimuth.
//
// Pixels are stored row-major: pixel (row, col) is at index row * cols + col. Each pixel has a
// colour, an intensity and the index of its valid 3D point in the dataset's PointCloud, or
// kInvalidPoint (-1) when the scanner saw nothing there.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/array.h"
#include "core/error.h"
#include "core/ids.h"
#include "core/vec.h"

namespace pcan::core {

struct PanoramicMap {
  std::string name;  // where it came from ("scan_0.ptx#1"); informative only
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  // Scan frame -> global frame, acting on column vectors: p_global = registration * p_local.
  Eigen::Matrix4d registration = Eigen::Matrix4d::Identity();
  // PTX header: scanner position and its X, Y, Z axes in the global frame (rows of axes).
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  bool hasColour = false;  // the source carried RGB; colours are grey from intensity otherwise

  Array<Rgb8> colours;             // rows * cols
  Array<float> intensity;          // rows * cols
  Array<std::int32_t> pointIndex;  // rows * cols, kInvalidPoint for invalid pixels

  [[nodiscard]] std::uint64_t pixelCount() const { return std::uint64_t{rows} * cols; }
  [[nodiscard]] std::uint64_t validPixelCount() const;
  // Allocates the three pixel arrays for rows * cols pixels (uninitialised).
  void allocatePixels();
  // Sizes agree with rows * cols; every point index is -1 or below pointCount.
  [[nodiscard]] Status validate(std::size_t pointCount) const;
};

}  // namespace pcan::core
