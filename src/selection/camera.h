#pragma once
// Camera: what the screen-space tools (screen_selection.h) need to know of a 3D view, as plain
// data: OpenGL's view and projection matrices (global frame, metres; the camera looks down its
// -z) and the viewport in pixels. Screen coordinates are pixels from the viewport's top-left
// corner, x right and y down, as mouse events give them; a pixel's centre is at +0.5.
// docs/formats.md describes the camera file the command line reads.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

#include "core/error.h"
#include "core/point_cloud.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  int width = 0, height = 0;

  // Finite matrices, an invertible view-projection and a viewport of at least 1 x 1.
  [[nodiscard]] core::Status validate() const;

  // A perspective camera at `eye` looking at `target` with +z up (OpenGL's lookAt and
  // perspective), the vertical field of view in degrees and the near/far planes in metres.
  [[nodiscard]] static Camera lookingAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fovYDeg,
                                        int width, int height, double nearM = 0.1, double farM = 100);
};

// Moving a selection sphere's centre (issue 4, tool 2), global frame. moveInViewPlane: as a drag of
// (dx, dy) pixels moves it on screen, in the plane through it parallel to the screen, so it stays
// under the cursor (unchanged when it is behind the camera). moveAlongView: along the camera's
// viewing direction by `metres` (positive: away from the camera).
[[nodiscard]] Eigen::Vector3d moveInViewPlane(const Camera& camera, const Eigen::Vector3d& point, double dxPx,
                                              double dyPx);
[[nodiscard]] Eigen::Vector3d moveAlongView(const Camera& camera, const Eigen::Vector3d& point, double metres);

// The global point at pixel (x, y), `depth` metres in front of the camera (eye-space -z): where
// Projector::project would put it. The thesis's frustum box is drawn from these.
[[nodiscard]] Eigen::Vector3d unproject(const Camera& camera, double x, double y, double depth);

// A point on screen: pixel coordinates and the distance in front of the camera (eye-space -z).
struct ScreenPoint {
  double x, y, depth;
};

// Projects points of one cloud (given as its local float offsets) with one camera: the products of
// the cloud's origin and the matrices are formed once, in double.
class Projector {
 public:
  Projector(const Camera& camera, const core::PointCloud& cloud);
  // nullopt when the point is behind the camera or outside its near/far range (clip w or z).
  [[nodiscard]] std::optional<ScreenPoint> project(const core::Vec3f& local) const {
    double x, y, depth;
    projectBatch(1, [&](std::size_t) { return local; }, &x, &y, &depth);
    if (std::isnan(x)) return std::nullopt;
    return ScreenPoint{x, y, depth};
  }
  // project() of n points at once, pointAt(k) giving the k-th: its pixel x and y and depth, x NaN
  // where project() gives nullopt. In the header, with the viewport folded into the matrix and in
  // loops the compiler vectorises: the screen index projects every point of a view several times
  // a build. project() is this with n = 1, so both agree to the bit.
  template <typename PointAt>
  void projectBatch(std::size_t n, PointAt pointAt, double* x, double* y, double* depth) const {
    constexpr std::size_t kMost = 256;
    double px[kMost], py[kMost], pz[kMost];
    for (std::size_t first = 0; first < n; first += kMost) {
      const std::size_t count = std::min(kMost, n - first);
      for (std::size_t k = 0; k < count; ++k) {
        const core::Vec3f p = pointAt(first + k);
        px[k] = p.x;
        py[k] = p.y;
        pz[k] = p.z;
      }
      projectColumns(count, px, py, pz, x + first, y + first, depth + first);
    }
  }
  // The frustum (in the cloud's local frame) of the screen rectangle [x0, x1] x [y0, y1] pixels,
  // between the camera's near and far planes.
  [[nodiscard]] spatial::Frustum frustumOf(double x0, double y0, double x1, double y1) const;

 private:
  // The arithmetic of projectBatch, on columns of coordinates: a plain loop the compiler
  // vectorises (camera.cpp is compiled without trapping math for it).
  void projectColumns(std::size_t n, const double* __restrict px, const double* __restrict py, const double* __restrict pz,
                      double* __restrict x, double* __restrict y, double* __restrict depth) const;

  Eigen::Matrix4d m_localToClip;  // projection * view * translate(origin)
  // Rows giving x pixels times clip w, y pixels times clip w, clip z, clip w and the depth.
  Eigen::Matrix<double, 5, 4, Eigen::RowMajor> m_toScreen;
  int m_width, m_height;
};

}  // namespace pcan::selection
