#include "selection/pixel_selection.h"

#include <string>

namespace pcan::selection {

core::Result<const core::PanoramicMap*> mapWithPixel(const core::Dataset& dataset, std::size_t mapIndex,
                                                     std::uint32_t row, std::uint32_t col) {
  if (mapIndex >= dataset.maps.size()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "scan " + std::to_string(mapIndex) + " does not exist (the dataset has " +
                               std::to_string(dataset.maps.size()) + " panoramic maps)");
  }
  const core::PanoramicMap& map = dataset.maps[mapIndex];
  if (row >= map.rows || col >= map.cols) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "pixel (" + std::to_string(row) + ", " + std::to_string(col) + ") is outside the " +
                               std::to_string(map.rows) + " x " + std::to_string(map.cols) + " map");
  }
  return &map;
}

core::Result<PixelSelection> pixelSelection(const core::Dataset& dataset, std::size_t mapIndex, std::uint32_t row,
                                            std::uint32_t col) {
  auto found = mapWithPixel(dataset, mapIndex, row, col);
  if (!found) return found.error();
  const core::PanoramicMap& map = *found.value();
  const std::uint32_t pixel = row * map.cols + col;
  PixelSelection s;
  if (map.pointIndex[pixel] >= 0) {
    s.points.push_back(static_cast<std::uint32_t>(map.pointIndex[pixel]));
  } else {
    s.invalidPixels.push_back(pixel);
  }
  return s;
}

}  // namespace pcan::selection
