#pragma once
// PointCloud: the valid 3D points of a dataset, as a structure of arrays.
//
// Positions are float offsets from a double-precision origin, so georeferenced coordinates such as
// (636896.33, 849087.70, 430.1) keep sub-millimetre precision: globalPosition() = origin + offset,
// computed in double. Every optional attribute array is either empty (absent) or holds exactly
// pointCount() entries; validate() checks that.
//
// Bytes per point (docs/architecture.md): position 12, normal 12, colour 3, alpha 1, intensity 4,
// curvature 4, scan index 2, row 4, col 4; each extra field 8. A PTX scan with normals and colour
// uses 12+12+3+4+2+4+4 = 41 B, so 50 M points take about 2 GB.
//
// Thread safety: concurrent reads are safe; writes need exclusive access.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/array.h"
#include "core/error.h"
#include "core/ids.h"
#include "core/scalar_type.h"
#include "core/vec.h"

namespace pcan::core {

// A per-point value the data model has no slot for (PLY "psz", "omg", LAS extra bytes...), kept so
// that converting a file never drops a value. Stored as double: exact for every PLY type.
struct ExtraField {
  std::string name;
  ScalarType sourceType = ScalarType::Float32;  // written back with this type
  Array<double> values;
};

class PointCloud {
 public:
  // ---- size --------------------------------------------------------------------------------
  [[nodiscard]] std::size_t pointCount() const { return positions.size(); }
  // Resizes positions and every attribute present; new entries are uninitialised.
  void resize(std::size_t count);
  // Removes every point i with removeMask[i] != 0 from all arrays, keeping the order of the rest.
  // Returns how many were removed. removeMask holds pointCount() entries.
  std::size_t removePoints(const std::vector<std::uint8_t>& removeMask);

  // ---- which attributes are present ---------------------------------------------------------
  [[nodiscard]] bool hasNormals() const { return !normals.empty(); }
  [[nodiscard]] bool hasColours() const { return !colours.empty(); }
  [[nodiscard]] bool hasAlpha() const { return !alpha.empty(); }
  [[nodiscard]] bool hasIntensity() const { return !intensity.empty(); }
  [[nodiscard]] bool hasCurvature() const { return !curvature.empty(); }
  // Points that came from panoramic maps carry scan index, row and col.
  [[nodiscard]] bool hasScanGrid() const { return !scanIndex.empty(); }

  // ---- coordinates --------------------------------------------------------------------------
  [[nodiscard]] Eigen::Vector3d globalPosition(std::size_t i) const {
    const Vec3f& p = positions[i];
    return origin + Eigen::Vector3d(p.x, p.y, p.z);
  }
  // Axis-aligned bounds of the offsets (min, max); both zero when empty.
  [[nodiscard]] std::pair<Eigen::Vector3f, Eigen::Vector3f> localBounds() const;
  // Approximate heap bytes of all arrays.
  [[nodiscard]] std::size_t memoryBytes() const;
  // Every non-empty attribute array has pointCount() entries, positions and normals are finite.
  [[nodiscard]] Status validate() const;
  [[nodiscard]] const ExtraField* findExtraField(const std::string& name) const;

  // ---- data (public: plain arrays, read and filled in place by io and spatial) ---------------
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // metres, global frame
  Array<Vec3f> positions;                            // metres, offsets from origin
  Array<Vec3f> normals;                              // unit length, oriented; empty when absent
  Array<Rgb8> colours;
  Array<std::uint8_t> alpha;
  Array<float> intensity;          // as stored in the source file (PTX: [0,1] or integer form)
  Array<float> curvature;          // lambda0 / sum(lambda), from normal estimation
  Array<std::uint16_t> scanIndex;  // MapId of the map the point came from
  Array<std::uint32_t> row;
  Array<std::uint32_t> col;
  std::vector<ExtraField> extraFields;
};

}  // namespace pcan::core
