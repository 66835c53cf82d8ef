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
  const Eigen::Vector3d back = eye - target;  // from the target to the eye
  m_target = target;
  m_distance = std::max(back.norm(), 1e-3);
  m_yaw = std::atan2(back.y(), back.x());
  m_pitch = std::clamp(std::asin(std::clamp(back.z() / m_distance, -1.0, 1.0)), -kMaxPitch, kMaxPitch);
}

void OrbitCamera::setScene(const Eigen::Vector3d& centre, double radius) {
  m_sceneCentre = centre;
  m_sceneRadius = std::max(radius, 1e-3);
}

void OrbitCamera::orbit(double dxPx, double dyPx) {
  m_yaw = std::remainder(m_yaw - dxPx * kRadiansPerPixel, 2 * std::numbers::pi);
  m_pitch = std::clamp(m_pitch + dyPx * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::zoom(double steps) {
  m_distance = std::clamp(m_distance * std::pow(kZoomPerStep, steps), 1e-3 * m_sceneRadius, 50 * m_sceneRadius);
}

void OrbitCamera::pan(double dxPx, double dyPx, int heightPx) {
  const selection::Camera c = camera(std::max(heightPx, 1), std::max(heightPx, 1));
  const Eigen::Vector3d right = c.view.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3d up = c.view.block<1, 3>(1, 0).transpose();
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

Eigen::Vector3d OrbitCamera::eye() const {
  return m_target + m_distance * Eigen::Vector3d(std::cos(m_pitch) * std::cos(m_yaw),
                                                 std::cos(m_pitch) * std::sin(m_yaw), std::sin(m_pitch));
}

selection::Camera OrbitCamera::camera(int widthPx, int heightPx) const {
  // Near and far hug the scene so the depth buffer keeps its precision where the points are.
  const double toCentre = (eye() - m_sceneCentre).norm();
  const double farM = toCentre + 1.5 * m_sceneRadius;
  const double nearM = std::max({toCentre - 1.5 * m_sceneRadius, 1e-4 * farM, 1e-3});
  return selection::Camera::lookingAt(eye(), m_target, kFovYDeg, std::max(widthPx, 1), std::max(heightPx, 1), nearM,
                                      farM);
}

}  // namespace pcan::gui
