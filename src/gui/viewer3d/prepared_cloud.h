#pragma once
// What the 3D view uploads for a document, already in draw order (draw_order.h): made on the
// worker that opened the document, so that the window's thread only copies it to the GPU, a chunk
// a frame (issue 14: no stall of the window over 100 ms while a scan opens).

#include <memory>
#include <vector>

#include "core/point_cloud.h"
#include "gui/viewer3d/chunk_positions.h"
#include "gui/viewer3d/draw_order.h"
#include "gui/viewer3d/point_colouring.h"
#include "spatial/octree.h"

namespace pcan::gui {

// The slots one GPU buffer holds. Several small buffers rather than one of the whole cloud: the
// driver's memory is new pages (about 15 us each to touch here), so a chunk a frame keeps each
// frame's share of that cost small (5 MB: 15 to 30 ms), and no single buffer needs a gigabyte.
constexpr std::uint32_t kChunkPoints = 1u << 18;

struct PreparedCloud {
  std::shared_ptr<const DrawOrder> order;
  ColourMode mode = ColourMode::Own;
  RampRange ramp;
  std::vector<ChunkPositions> positions;  // slot order, chunk k holding slots from k * kChunkPoints
  core::Array<std::uint16_t> counts;      // the quantised chunks' counts, three a slot
  core::Array<core::Rgb8> colours;     // slot order, of `mode`
};

// The mode a cloud opens in: its own colours (or intensity), else height.
[[nodiscard]] ColourMode firstColourMode(const core::PointCloud& cloud);
// `octree` is the document's, over `cloud` (the pages are its runs).
[[nodiscard]] PreparedCloud prepareCloud(const core::PointCloud& cloud, std::shared_ptr<const spatial::Octree> octree,
                                         ColourMode mode);

}  // namespace pcan::gui
