#pragma once
// OrbitCamera: the 3D view's arcball camera (thesis 5.6.1), as plain numbers with no Qt, so the
// view's mouse handling is arithmetic that tests can check: it circles a target point at a
// distance, at an azimuth (yaw, around +z) and an elevation (pitch, up from the horizon). Its
// selection::Camera is what the view draws with and what the screen tools select with, so what a
// person sees under the cursor is what a click takes.

#include <Eigen/Core>

#include "selection/camera.h"

namespace pcan::gui {

enum class StandardView { Top, Front, Side };

class OrbitCamera {
 public:
  // The camera `c` looks from `eye` at `target` (the first view: selection::overviewCamera).
  void lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);
  // The scene's bounding sphere: it sets the near and far planes, and what fit() frames.
  void setScene(const Eigen::Vector3d& centre, double radius);

  // A drag of (dx, dy) pixels: right turns the scene right, down tilts it toward the viewer.
  void orbit(double dxPx, double dyPx);
  // Positive steps come closer (a wheel's notch is one step); the target never moves.
  void zoom(double steps);
  // A drag of (dx, dy) pixels in a view `heightPx` tall moves the scene with the cursor.
  void pan(double dxPx, double dyPx, int heightPx);
  // The whole scene in view, from the present direction.
  void fit();
  void setStandardView(StandardView view);

  [[nodiscard]] Eigen::Vector3d eye() const;
  [[nodiscard]] const Eigen::Vector3d& target() const { return m_target; }
  [[nodiscard]] double distance() const { return m_distance; }
  [[nodiscard]] double yawRad() const { return m_yaw; }
  [[nodiscard]] double pitchRad() const { return m_pitch; }
  [[nodiscard]] selection::Camera camera(int widthPx, int heightPx) const;

  static constexpr double kFovYDeg = 45;

 private:
  Eigen::Vector3d m_target = Eigen::Vector3d::Zero();
  double m_distance = 10, m_yaw = -1.5707963267948966, m_pitch = 0.8726646259971648;  // from the south, 50 deg down
  Eigen::Vector3d m_sceneCentre = Eigen::Vector3d::Zero();
  double m_sceneRadius = 1;
};

}  // namespace pcan::gui
