#include "core/dataset.h"

namespace pcan::core {

Status Dataset::validate() const {
  if (auto s = cloud.validate(); !s) return s;
  for (const auto& map : maps) {
    if (auto s = map.validate(cloud.pointCount()); !s) return s;
  }
  if (cloud.hasScanGrid()) {
    for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
      if (cloud.scanIndex[i] >= maps.size()) {
        return makeError(ErrorCode::InvalidValue, "point " + std::to_string(i) + " refers to map " +
                                                      std::to_string(cloud.scanIndex[i]) + " of " +
                                                      std::to_string(maps.size()));
      }
    }
  }
  return {};
}

void Dataset::clearKeepingCapacity() {
  PointCloud& c = cloud;
  c.origin.setZero();
  c.positions.clear();
  c.normals.clear();
  c.colours.clear();
  c.alpha.clear();
  c.intensity.clear();
  c.curvature.clear();
  c.scanIndex.clear();
  c.row.clear();
  c.col.clear();
  c.extraFields.clear();
  maps.clear();
  notes.clear();
  sourceFormat.clear();
}

}  // namespace pcan::core
