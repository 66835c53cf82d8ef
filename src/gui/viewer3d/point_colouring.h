#pragma once
// What colour each point is drawn in before groups are laid over it (issue 14): the file's own
// colour, its intensity, its normal, its height, or a per-point value on a colour ramp. Plain
// arrays in, plain arrays out (no Qt): the view uploads the answer once per choice.

#include <optional>
#include <string>
#include <vector>

#include "core/point_cloud.h"
#include "core/vec.h"

namespace pcan::gui {

enum class ColourMode { Own, Intensity, Normal, Height, Curvature };

// What a mode can show for this cloud: Own where it has colours or intensity (grey), Intensity,
// Normal and Curvature where it has them; Height always.
[[nodiscard]] bool available(ColourMode mode, const core::PointCloud& cloud);
[[nodiscard]] std::string nameOf(ColourMode mode);

// The ramp's two ends, for the legend: the value at blue (0) and at red (1).
struct RampRange {
  float low = 0, high = 1;
};

// One colour per point. A mode the cloud cannot show gives grey. `range`, when given, receives the
// ramp's ends (height, intensity and curvature are ramped between their 1st and 99th percentiles,
// so a few outliers do not wash the rest out).
[[nodiscard]] std::vector<core::Rgb8> pointColours(const core::PointCloud& cloud, ColourMode mode,
                                                   RampRange* range = nullptr);

// The ramp itself, t in [0, 1]: blue, cyan, green, yellow, red.
[[nodiscard]] core::Rgb8 rampColour(float t);

}  // namespace pcan::gui
