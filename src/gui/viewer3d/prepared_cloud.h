#pragma once
// What the 3D view uploads for a document, already in draw order (draw_order.h): made on the
// worker that opened the document, so that the window's thread only copies it to the GPU, a chunk
// a frame (issue 14: no stall of the window over 100 ms while a scan opens).

#include <memory>

#include "core/point_cloud.h"
#include "gui/viewer3d/draw_order.h"
#include "gui/viewer3d/point_colouring.h"
#include "spatial/octree.h"

namespace pcan::gui {

struct PreparedCloud {
  std::shared_ptr<const DrawOrder> order;
  ColourMode mode = ColourMode::Own;
  RampRange ramp;
  core::Array<core::Vec3f> positions;  // slot order
  core::Array<core::Rgb8> colours;     // slot order, of `mode`
  core::Array<std::uint8_t> selected;  // point order, all 0 (made here: 50 MB of new pages at 50 M points)
};

// The mode a cloud opens in: its own colours (or intensity), else height.
[[nodiscard]] ColourMode firstColourMode(const core::PointCloud& cloud);
// `octree` is the document's, over `cloud` (the pages are its runs).
[[nodiscard]] PreparedCloud prepareCloud(const core::PointCloud& cloud, std::shared_ptr<const spatial::Octree> octree,
                                         ColourMode mode);

}  // namespace pcan::gui
