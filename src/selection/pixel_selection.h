#pragma once
// A single pixel of a panoramic map (issue 4, tool 6): its point, or the pixel itself when it is
// invalid, as a PixelSelection (region_growing.h).

#include "core/dataset.h"
#include "core/error.h"
#include "selection/region_growing.h"

namespace pcan::selection {

// The map `mapIndex`, when it exists and holds pixel (row, col); a clear error otherwise.
[[nodiscard]] core::Result<const core::PanoramicMap*> mapWithPixel(const core::Dataset& dataset, std::size_t mapIndex,
                                                                   std::uint32_t row, std::uint32_t col);

// Row-major pixel row * cols + col of map `mapIndex`; outside the map or no such map: an error.
[[nodiscard]] core::Result<PixelSelection> pixelSelection(const core::Dataset& dataset, std::size_t mapIndex,
                                                          std::uint32_t row, std::uint32_t col);

}  // namespace pcan::selection
