#include "selection/camera.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace pcan::selection {

core::Status Camera::validate() const {
  if (!view.allFinite() || !projection.allFinite()) {
    return core::makeError(core::ErrorCode::InvalidValue, "camera: the view and projection matrices must be finite");
  }
  if (width < 1 || height < 1) {
    return core::makeError(core::ErrorCode::InvalidValue, "camera: the viewport must be at least 1 x 1 pixels");
  }
  const double det = (projection * view).determinant();
  if (!std::isfinite(det) || std::abs(det) < 1e-300) {
    return core::makeError(core::ErrorCode::InvalidValue, "camera: the view-projection matrix is singular");
  }
  return {};
}

Camera Camera::lookingAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fovYDeg, int width,
                         int height, double nearM, double farM) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Camera c;
  c.view.setIdentity();
  c.view.block<1, 3>(0, 0) = s.transpose();
  c.view.block<1, 3>(1, 0) = u.transpose();
  c.view.block<1, 3>(2, 0) = -f.transpose();
  c.view.block<3, 1>(0, 3) = -c.view.block<3, 3>(0, 0) * eye;
  const double t = 1.0 / std::tan(fovYDeg * std::numbers::pi / 360.0);
  c.projection.setZero();
  c.projection(0, 0) = t * height / width;
  c.projection(1, 1) = t;
  c.projection(2, 2) = -(farM + nearM) / (farM - nearM);
  c.projection(2, 3) = -2 * farM * nearM / (farM - nearM);
  c.projection(3, 2) = -1;
  c.width = width;
  c.height = height;
  return c;
}

Eigen::Vector3d moveInViewPlane(const Camera& camera, const Eigen::Vector3d& point, double dxPx, double dyPx) {
  const Eigen::Matrix4d viewProjection = camera.projection * camera.view;
  const Eigen::Vector4d clip = viewProjection * point.homogeneous();
  if (!(clip.w() > 0) || camera.width < 1 || camera.height < 1) return point;
  // Same normalised depth (so the same distance in front of the camera), new screen position.
  Eigen::Vector4d ndc = clip / clip.w();
  ndc.x() += 2.0 * dxPx / camera.width;
  ndc.y() -= 2.0 * dyPx / camera.height;  // screen y points down
  const Eigen::Vector4d moved = viewProjection.inverse() * ndc;
  return moved.head<3>() / moved.w();
}

Eigen::Vector3d moveAlongView(const Camera& camera, const Eigen::Vector3d& point, double metres) {
  // The view matrix's third row is the camera's +z axis in the global frame; it looks down -z.
  const Eigen::Vector3d backward = camera.view.block<1, 3>(2, 0).transpose();
  return point - metres * backward.normalized();
}

Eigen::Vector3d unproject(const Camera& camera, double x, double y, double depth) {
  // The pixel's ray in eye space, through its points on the near and far planes, then the point
  // of it `depth` in front.
  const double ndcX = 2.0 * x / camera.width - 1.0, ndcY = 1.0 - 2.0 * y / camera.height;
  const Eigen::Matrix4d toEye = camera.projection.inverse();
  const Eigen::Vector4d a = toEye * Eigen::Vector4d(ndcX, ndcY, -1, 1), b = toEye * Eigen::Vector4d(ndcX, ndcY, 1, 1);
  const Eigen::Vector3d nearPoint = a.head<3>() / a.w(), farPoint = b.head<3>() / b.w();
  const Eigen::Vector3d along = farPoint - nearPoint;
  const double t = std::abs(along.z()) > 0 ? (-depth - nearPoint.z()) / along.z() : 0;
  const Eigen::Vector3d eye = nearPoint + t * along;
  return (camera.view.inverse() * eye.homogeneous()).head<3>();
}

Projector::Projector(const Camera& camera, const core::PointCloud& cloud)
    : m_width(camera.width), m_height(camera.height) {
  Eigen::Matrix4d fromLocal = Eigen::Matrix4d::Identity();
  fromLocal.block<3, 1>(0, 3) = cloud.origin;
  m_localToEye = camera.view * fromLocal;
  m_localToClip = camera.projection * m_localToEye;
}

std::optional<ScreenPoint> Projector::project(const core::Vec3f& local) const {
  const Eigen::Vector4d p(local.x, local.y, local.z, 1.0);
  const Eigen::Vector4d clip = m_localToClip * p;
  if (!(clip.w() > 0) || clip.z() < -clip.w() || clip.z() > clip.w()) return std::nullopt;
  const double ndcX = clip.x() / clip.w(), ndcY = clip.y() / clip.w();
  const double depth = -(m_localToEye.row(2).dot(p));
  return ScreenPoint{(ndcX + 1.0) * 0.5 * m_width, (1.0 - ndcY) * 0.5 * m_height, depth};
}

spatial::Frustum Projector::frustumOf(double x0, double y0, double x1, double y1) const {
  // Pixels to normalised device coordinates (y flips), then the matrix that maps the rectangle's
  // NDC range onto [-1, 1], so that the clip volume of (that * localToClip) is the rectangle's.
  const double left = 2.0 * x0 / m_width - 1.0, right = 2.0 * x1 / m_width - 1.0;
  const double top = 1.0 - 2.0 * y0 / m_height, bottom = 1.0 - 2.0 * y1 / m_height;
  Eigen::Matrix4d toUnit = Eigen::Matrix4d::Identity();
  toUnit(0, 0) = 2.0 / (right - left);
  toUnit(0, 3) = -(right + left) / (right - left);
  toUnit(1, 1) = 2.0 / (top - bottom);
  toUnit(1, 3) = -(top + bottom) / (top - bottom);
  return spatial::Frustum::fromViewProjection((toUnit * m_localToClip).cast<float>());
}

}  // namespace pcan::selection
