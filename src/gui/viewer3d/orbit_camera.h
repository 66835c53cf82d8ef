#pragma once
// OrbitCamera: the 3D view's camera (thesis 5.6.1), as plain numbers with no Qt, so the view's
// mouse handling is arithmetic that tests can check. It circles a target point at a distance, at
// an azimuth (yaw, around the up axis) and an elevation (pitch, up from the horizon); as a fly
// camera it turns about its eye instead and moves with it. The up axis is +z unless the model is
// transformed (a scan whose up is +y): the camera then works in a frame where that axis is up.
// Its selection::Camera is what the view draws with and what the screen tools select with, so
// what a person sees under the cursor is what a click takes.

#include <Eigen/Core>
#include <Eigen/Geometry>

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
  // Fly camera: a drag turns the view about the eye (right turns right, down looks down); move
  // goes along the view, to its right and up, in metres, the target with it.
  void look(double dxPx, double dyPx);
  void move(double forwardM, double rightM, double upM);
  // The model's up direction (global frame, any length); +z by default.
  void setUpAxis(const Eigen::Vector3d& up);
  [[nodiscard]] Eigen::Vector3d upAxis() const { return m_toUpright.inverse() * Eigen::Vector3d::UnitZ(); }
  [[nodiscard]] double sceneRadius() const { return m_sceneRadius; }
  // Positive steps come closer (a wheel's notch is one step); the target never moves.
  void zoom(double steps);
  // A drag of (dx, dy) pixels in a view `heightPx` tall moves the scene with the cursor.
  void pan(double dxPx, double dyPx, int heightPx);
  // The whole scene in view, from the present direction.
  void fit();
  void setStandardView(StandardView view);

  [[nodiscard]] Eigen::Vector3d eye() const;
  [[nodiscard]] Eigen::Vector3d target() const { return m_toUpright.inverse() * m_target; }
  [[nodiscard]] double distance() const { return m_distance; }
  [[nodiscard]] double yawRad() const { return m_yaw; }
  [[nodiscard]] double pitchRad() const { return m_pitch; }
  [[nodiscard]] selection::Camera camera(int widthPx, int heightPx) const;

  static constexpr double kFovYDeg = 45;

 private:
  [[nodiscard]] Eigen::Vector3d backward() const;  // unit, from the target to the eye, upright frame
  [[nodiscard]] Eigen::Vector3d uprightEye() const { return m_target + m_distance * backward(); }

  // Everything below is in the upright frame: m_toUpright * global.
  Eigen::Quaterniond m_toUpright = Eigen::Quaterniond::Identity();
  Eigen::Vector3d m_target = Eigen::Vector3d::Zero();
  double m_distance = 10, m_yaw = -1.5707963267948966, m_pitch = 0.8726646259971648;  // from the south, 50 deg down
  Eigen::Vector3d m_sceneCentre = Eigen::Vector3d::Zero();
  double m_sceneRadius = 1;
};

}  // namespace pcan::gui
