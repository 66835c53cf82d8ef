#pragma once
// LAS writer (LAS 1.4, point format 6, or 7 with colour): docs/formats.md, "LAS".
//
// Coordinates as integers of a millimetre (coarser when the cloud spans more than 2 000 km)
// around an offset at the centre of its bounds; intensity in 16 bits (PTX's [0, 1] × 65535, Leica's
// -2048..2047 + 2048 × 16, others as they are), 16-bit colour (8-bit × 257), and the
// fields the LAS reader names (Classification, ReturnNumber, GpsTime ...) where the cloud has
// them, so a LAS read and written comes back the same; every other extra field, and the caller's
// uint32 fields (a label export's `group`), as extra bytes described in the 1.4 VLR. A class
// table given goes into the classification lookup VLR (LASF_Spec 0). Written atomically.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"

namespace pcan::io {

struct LasWriteOptions {
  std::vector<std::uint8_t> classification;                      // a class a point (replaces the cloud's)
  std::vector<std::pair<std::uint8_t, std::string>> classNames;  // the lookup VLR: class, description
  std::vector<std::pair<std::string, std::vector<std::uint32_t>>> uint32Fields;  // extra bytes, a value a point
};

[[nodiscard]] core::Status writeLas(const std::string& path, const core::PointCloud& cloud,
                                    const LasWriteOptions& options = {});

// ASPRS's standard class of a label name (case-insensitive: "ground" 2, "building" 6, "water" 9,
// ...), or 0 when none is.
[[nodiscard]] std::uint8_t standardLasClass(const std::string& label);

}  // namespace pcan::io
