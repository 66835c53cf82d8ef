#pragma once
// What the 3D view uploads for a document, already in draw order (draw_order.h): made on the
// worker that opened the document, so that the window's thread only copies it to the GPU, a chunk
// a frame (issue 14: no stall of the window over 100 ms while a scan opens).

#include <vector>

#include "annotation/annotation.h"
#include "core/point_cloud.h"
#include "gui/viewer3d/draw_order.h"
#include "gui/viewer3d/point_colouring.h"

namespace pcan::gui {

struct PreparedCloud {
  LevelOfDetailOrder order;
  ColourMode mode = ColourMode::Own;
  RampRange ramp;
  core::Array<core::Vec3f> positions;  // slot order
  core::Array<core::Rgb8> colours;     // slot order, of `mode`
  core::Array<std::uint32_t> groups;   // slot order, each point's group (core::kNoGroup: none)
  core::Array<std::uint8_t> selected;  // slot order, all 0 (made here: 50 MB of new pages at 50 M points)
};

// The mode a cloud opens in: its own colours (or intensity), else height.
[[nodiscard]] ColourMode firstColourMode(const core::PointCloud& cloud);
[[nodiscard]] PreparedCloud prepareCloud(const core::PointCloud& cloud, const annotation::Annotation& annotation,
                                         ColourMode mode);

}  // namespace pcan::gui
