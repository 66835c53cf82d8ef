#include "core/panoramic_map.h"

#include <algorithm>

namespace pcan::core {

std::uint64_t PanoramicMap::validPixelCount() const {
  return static_cast<std::uint64_t>(
      std::count_if(pointIndex.begin(), pointIndex.end(), [](std::int32_t p) { return p >= 0; }));
}

void PanoramicMap::allocatePixels() {
  const auto n = static_cast<std::size_t>(pixelCount());
  colours.resize(n);
  intensity.resize(n);
  pointIndex.resize(n);
}

Status PanoramicMap::validate(std::size_t pointCount) const {
  const auto n = pixelCount();
  if (colours.size() != n || intensity.size() != n || pointIndex.size() != n) {
    return makeError(ErrorCode::CountMismatch,
                     "map '" + name + "' pixel arrays do not hold rows*cols = " + std::to_string(n) + " entries");
  }
  for (std::int32_t p : pointIndex) {
    if (p < kInvalidPoint || (p >= 0 && static_cast<std::size_t>(p) >= pointCount)) {
      return makeError(ErrorCode::InvalidValue, "map '" + name + "' pixel refers to point " + std::to_string(p) +
                                                    " of " + std::to_string(pointCount));
    }
  }
  return {};
}

}  // namespace pcan::core
