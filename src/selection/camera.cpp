#include "selection/camera.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>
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
  const Eigen::Matrix4d localToEye = camera.view * fromLocal;
  m_localToClip = camera.projection * localToEye;
  // Pixels: x = (clip x / w + 1) W / 2, y = (1 - clip y / w) H / 2.
  m_toScreen.row(0) = 0.5 * m_width * (m_localToClip.row(0) + m_localToClip.row(3));
  m_toScreen.row(1) = 0.5 * m_height * (m_localToClip.row(3) - m_localToClip.row(1));
  m_toScreen.row(2) = m_localToClip.row(2);
  m_toScreen.row(3) = m_localToClip.row(3);
  m_toScreen.row(4) = -localToEye.row(2);
}

void Projector::projectColumns(std::size_t n, const double* __restrict px, const double* __restrict py,
                             const double* __restrict pz, double* __restrict x, double* __restrict y,
                             double* __restrict depth) const {
  const auto& m = m_toScreen;
  const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2), m03 = m(0, 3), m10 = m(1, 0), m11 = m(1, 1),
               m12 = m(1, 2), m13 = m(1, 3), m20 = m(2, 0), m21 = m(2, 1), m22 = m(2, 2), m23 = m(2, 3),
               m30 = m(3, 0), m31 = m(3, 1), m32 = m(3, 2), m33 = m(3, 3), m40 = m(4, 0), m41 = m(4, 1),
               m42 = m(4, 2), m43 = m(4, 3);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = px[k], b = py[k], c = pz[k];
    const double w = m30 * a + m31 * b + m32 * c + m33;
    const double clipZ = m20 * a + m21 * b + m22 * c + m23;
    const double sx = (m00 * a + m01 * b + m02 * c + m03) / w;
    // Behind the camera or clipped: NaN, which fails every comparison. No branch: vectorised.
    const bool inside = (w > 0) & (clipZ >= -w) & (clipZ <= w);
    x[k] = inside ? sx : std::numeric_limits<double>::quiet_NaN();
    y[k] = (m10 * a + m11 * b + m12 * c + m13) / w;
    depth[k] = m40 * a + m41 * b + m42 * c + m43;
  }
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
