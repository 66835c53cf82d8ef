#include "core/point_cloud.h"

#include <cmath>

namespace pcan::core {

namespace {
template <typename A>
void resizeIfPresent(A& array, std::size_t count) {
  if (!array.empty()) array.resize(count);
}
template <typename A>
bool sizeMatches(const A& array, std::size_t count) {
  return array.empty() || array.size() == count;
}
template <typename A>
std::size_t bytesOf(const A& array) {
  return array.capacity() * sizeof(typename A::value_type);
}
}  // namespace

void PointCloud::resize(std::size_t count) {
  positions.resize(count);
  resizeIfPresent(normals, count);
  resizeIfPresent(colours, count);
  resizeIfPresent(alpha, count);
  resizeIfPresent(intensity, count);
  resizeIfPresent(curvature, count);
  resizeIfPresent(scanIndex, count);
  resizeIfPresent(row, count);
  resizeIfPresent(col, count);
  for (auto& field : extraFields) field.values.resize(count);
}

namespace {
template <typename A>
void compact(A& array, const std::vector<std::uint8_t>& removeMask) {
  if (array.empty()) return;
  std::size_t out = 0;
  for (std::size_t i = 0; i < array.size(); ++i) {
    if (!removeMask[i]) array[out++] = array[i];
  }
  array.resize(out);
}
}  // namespace

std::size_t PointCloud::removePoints(const std::vector<std::uint8_t>& removeMask) {
  const std::size_t before = pointCount();
  compact(positions, removeMask);
  compact(normals, removeMask);
  compact(colours, removeMask);
  compact(alpha, removeMask);
  compact(intensity, removeMask);
  compact(curvature, removeMask);
  compact(scanIndex, removeMask);
  compact(row, removeMask);
  compact(col, removeMask);
  for (auto& field : extraFields) compact(field.values, removeMask);
  return before - pointCount();
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> PointCloud::localBounds() const {
  if (positions.empty()) return {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  Eigen::Vector3f lo(positions[0].x, positions[0].y, positions[0].z);
  Eigen::Vector3f hi = lo;
  for (const Vec3f& p : positions) {
    lo = lo.cwiseMin(Eigen::Vector3f(p.x, p.y, p.z));
    hi = hi.cwiseMax(Eigen::Vector3f(p.x, p.y, p.z));
  }
  return {lo, hi};
}

std::size_t PointCloud::memoryBytes() const {
  std::size_t total = bytesOf(positions) + bytesOf(normals) + bytesOf(colours) + bytesOf(alpha) + bytesOf(intensity) +
                      bytesOf(curvature) + bytesOf(scanIndex) + bytesOf(row) + bytesOf(col);
  for (const auto& field : extraFields) total += bytesOf(field.values);
  return total;
}

Status PointCloud::validate() const {
  const std::size_t n = pointCount();
  const bool sizesOk = sizeMatches(normals, n) && sizeMatches(colours, n) && sizeMatches(alpha, n) &&
                       sizeMatches(intensity, n) && sizeMatches(curvature, n) && sizeMatches(scanIndex, n) &&
                       sizeMatches(row, n) && sizeMatches(col, n);
  if (!sizesOk) {
    return makeError(ErrorCode::CountMismatch, "an attribute array does not hold one entry per point");
  }
  if (hasScanGrid() && (row.empty() || col.empty())) {
    return makeError(ErrorCode::CountMismatch, "scan index present without row and col");
  }
  for (const auto& field : extraFields) {
    if (field.values.size() != n) {
      return makeError(ErrorCode::CountMismatch, "extra field '" + field.name + "' has " +
                                                     std::to_string(field.values.size()) + " values for " +
                                                     std::to_string(n) + " points");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& p = positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      return makeError(ErrorCode::InvalidValue, "point " + std::to_string(i) + " is not finite");
    }
  }
  return {};
}

const ExtraField* PointCloud::findExtraField(const std::string& name) const {
  for (const auto& field : extraFields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

}  // namespace pcan::core
