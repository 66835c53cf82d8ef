#include "gui/viewer3d/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pcan::gui {

namespace {

constexpr double kRadiansPerPixel = 0.008;
constexpr double kZoomPerStep = 0.85;
// Straight up or down the view's "up" (+z) is undefined: stop just short of it.
constexpr double kMaxPitch = 89.5 * std::numbers::pi / 180;

}  // namespace

void OrbitCamera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d back = m_toUpright * (eye - target);  // from the target to the eye
  m_target = m_toUpright * target;
  m_distance = std::max(back.norm(), 1e-3);
  m_yaw = std::atan2(back.y(), back.x());
  m_pitch = std::clamp(std::asin(std::clamp(back.z() / m_distance, -1.0, 1.0)), -kMaxPitch, kMaxPitch);
}

void OrbitCamera::setScene(const Eigen::Vector3d& centre, double radius) {
  m_sceneCentre = m_toUpright * centre;
  m_sceneRadius = std::max(radius, 1e-3);
}

void OrbitCamera::orbit(double dxPx, double dyPx) {
  m_yaw = std::remainder(m_yaw - dxPx * kRadiansPerPixel, 2 * std::numbers::pi);
  m_pitch = std::clamp(m_pitch + dyPx * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::look(double dxPx, double dyPx) {
  const Eigen::Vector3d eye = uprightEye();
  orbit(dxPx, dyPx);
  m_target = eye - m_distance * backward();
}

void OrbitCamera::move(double forwardM, double rightM, double upM) {
  const Eigen::Vector3d forward = -backward();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  m_target += forwardM * forward + rightM * right + upM * Eigen::Vector3d::UnitZ();
}

void OrbitCamera::setUpAxis(const Eigen::Vector3d& up) {
  if (!(up.norm() > 0)) return;
  // Keep what is looked at, and from where, while the frame turns under them.
  const Eigen::Vector3d eyeGlobal = eye(), targetGlobal = target();
  const Eigen::Vector3d centreGlobal = m_toUpright.inverse() * m_sceneCentre;
  m_toUpright = Eigen::Quaterniond::FromTwoVectors(up.normalized(), Eigen::Vector3d::UnitZ());
  m_sceneCentre = m_toUpright * centreGlobal;
  lookAt(eyeGlobal, targetGlobal);
}

void OrbitCamera::zoom(double steps) {
  m_distance = std::clamp(m_distance * std::pow(kZoomPerStep, steps), 1e-3 * m_sceneRadius, 50 * m_sceneRadius);
}

void OrbitCamera::pan(double dxPx, double dyPx, int heightPx) {
  const Eigen::Vector3d forward = -backward();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double metresPerPixel =
      2 * m_distance * std::tan(kFovYDeg * std::numbers::pi / 360) / std::max(heightPx, 1);
  m_target += (-dxPx * right + dyPx * up) * metresPerPixel;
}

void OrbitCamera::fit() {
  m_target = m_sceneCentre;
  m_distance = m_sceneRadius / std::sin(kFovYDeg * std::numbers::pi / 360);
}

void OrbitCamera::setStandardView(StandardView view) {
  switch (view) {
    case StandardView::Top: m_yaw = -std::numbers::pi / 2, m_pitch = kMaxPitch; break;
    case StandardView::Front: m_yaw = -std::numbers::pi / 2, m_pitch = 0; break;
    case StandardView::Side: m_yaw = 0, m_pitch = 0; break;
  }
  fit();
}

Eigen::Vector3d OrbitCamera::backward() const {
  return {std::cos(m_pitch) * std::cos(m_yaw), std::cos(m_pitch) * std::sin(m_yaw), std::sin(m_pitch)};
}

Eigen::Vector3d OrbitCamera::eye() const { return m_toUpright.inverse() * uprightEye(); }

selection::Camera OrbitCamera::camera(int widthPx, int heightPx) const {
  // Near and far hug the scene so the depth buffer keeps its precision where the points are.
  const double toCentre = (uprightEye() - m_sceneCentre).norm();
  const double farM = toCentre + 1.5 * m_sceneRadius;
  const double nearM = std::max({toCentre - 1.5 * m_sceneRadius, 1e-4 * farM, 1e-3});
  selection::Camera c = selection::Camera::lookingAt(uprightEye(), m_target, kFovYDeg, std::max(widthPx, 1),
                                                     std::max(heightPx, 1), nearM, farM);
  // Global -> upright, then the upright camera: one view matrix in the global frame.
  Eigen::Matrix4d toUpright = Eigen::Matrix4d::Identity();
  toUpright.block<3, 3>(0, 0) = m_toUpright.toRotationMatrix();
  c.view = c.view * toUpright;
  return c;
}

}  // namespace pcan::gui
