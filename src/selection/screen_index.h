#pragma once
// ScreenIndex: what one camera sees, projected once and binned by pixel, so that the screen tools
// (issue 4, tools 3 to 5) answer each mouse move of a rectangle, lasso or brush from the bins
// instead of projecting the cloud again: the camera does not move while the user draws. The GUI
// rebuilds it when the camera comes to rest or the view options change (a 5 M point cloud takes
// about a tenth of a second; docs/performance.md); the one-shot functions of screen_selection.h
// build one over their own screen bounds. Built, it is read-only: queries may run on any thread.
//
// Visible points only, by default: a point counts when OpenGL would show it, as a user sees it.
// Each point covers the pixels OpenGL draws it on (PointFootprint: the n x n pixels whose centres
// lie within n / 2 of its projection, n the point size); a pixel's front depth is the smallest
// depth of the points covering it, rounded to float; a point is visible when, at one or more of its pixels, its depth
// is at most the front depth plus depthToleranceM (points on the same surface stay visible).
// `visibleOnly = false` keeps every point, at every depth. Either way a point belongs to the pixel
// its projection falls in: a tool's shape takes it when that pixel's centre is inside.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/array.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/point_cloud.h"
#include "selection/camera.h"
#include "selection/screen_spans.h"
#include "spatial/octree.h"

namespace pcan::selection {

struct ViewOptions {
  bool visibleOnly = true;
  double pointSizePx = 3;
  double depthToleranceM = 0.05;
  // Points above this height (z of the cloud's positions, its local frame) are not drawn (the
  // window's cut ceiling): they neither hide nor are selected.
  double cutAboveZ = std::numeric_limits<double>::infinity();
  // Points marked here are not drawn either (the window's "groups only": the cloud hidden).
  std::shared_ptr<const std::vector<bool>> hidden;
  [[nodiscard]] bool drawn(const core::PointCloud& cloud, std::uint32_t id) const {
    return cloud.positions[id].z <= cutAboveZ && !(hidden && (*hidden)[id]);
  }
  friend bool operator==(const ViewOptions&, const ViewOptions&) = default;
};

// The square of pixels a point of pointSizePx covers (rounded, at least 1: n), as OpenGL rasterises
// it: pixels anchor - before .. anchor + after in each axis, where the anchor is the pixel the
// projection falls in for odd n, and the pixel corner nearest it for even n (the pixel right of and
// below that corner).
struct PointFootprint {
  int n = 1, before = 0, after = 0;
  [[nodiscard]] static PointFootprint of(double pointSizePx);
  [[nodiscard]] int anchor(double coordinate) const {
    const double c = n % 2 == 0 ? coordinate + 0.5 : coordinate;
    return c >= 0 ? static_cast<int>(c) : static_cast<int>(std::floor(c));  // there the cast is the floor, and cheaper
  }
};

// Metres in front of the camera, both ends included: the thesis's adjustable frustum depth.
using DepthRange = std::optional<std::pair<double, double>>;

struct ScreenSelection {
  std::vector<std::uint32_t> ids;              // sorted
  double nearestDepth = 0, farthestDepth = 0;  // of the selected points; 0 when none
};

// The frustum the GUI draws for a rectangle selection (thesis 5.5.2): near and far at the nearest
// and farthest selected depth, defaultDepthM deep when those coincide (one point); nullopt when
// nothing is selected.
[[nodiscard]] std::optional<std::pair<double, double>> frustumDepths(const ScreenSelection& selection,
                                                                     double defaultDepthM = 1.0);

class ScreenIndex {
 public:
  // Bins the points the camera shows in `region` (the whole viewport when absent): each point by
  // the pixel its projection falls in, hidden points left out when options.visibleOnly. Points
  // clipped by the camera's near and far planes are left out. On both cores, with no memory per
  // point of the cloud (a few passes that project the points again instead); the order of the
  // points within a pixel is not defined. `progress` may cancel it (the camera moved again): the
  // index is then empty and the error Cancelled. A new build reuses the buffers of the last one.
  [[nodiscard]] core::Status build(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                                   const ViewOptions& options, std::optional<PixelBox> region = {},
                                   core::ProgressSink* progress = nullptr);

  // The points whose pixel lies on one of `spans` (those outside region() count for nothing).
  [[nodiscard]] ScreenSelection select(std::span<const PixelSpan> spans, const DepthRange& depth = {}) const;
  // The tools' shapes (screen_spans.h): pixel centres inside the rectangle, inside the polygon by
  // the even-odd rule, within radiusPx of the path.
  [[nodiscard]] ScreenSelection rectangle(double x0, double y0, double x1, double y1,
                                          const DepthRange& depth = {}) const;
  [[nodiscard]] ScreenSelection lasso(std::span<const Eigen::Vector2d> polygon, const DepthRange& depth = {}) const;
  [[nodiscard]] ScreenSelection brush(std::span<const Eigen::Vector2d> path, double radiusPx,
                                      const DepthRange& depth = {}) const;
  // The same into `into`, whose memory is reused: a drag asks on every move (a fresh answer of
  // 13 M points was 0.2 s of new pages at 100 M).
  void select(std::span<const PixelSpan> spans, const DepthRange& depth, ScreenSelection& into) const;
  void rectangle(double x0, double y0, double x1, double y1, const DepthRange& depth, ScreenSelection& into) const;
  void lasso(std::span<const Eigen::Vector2d> polygon, const DepthRange& depth, ScreenSelection& into) const;
  void brush(std::span<const Eigen::Vector2d> path, double radiusPx, const DepthRange& depth,
             ScreenSelection& into) const;

  // Empties the index and gives back its memory per point (the bins, the candidates), keeping
  // what a next build of a view of the same size reuses (per pixel and per thread).
  void releasePointMemory();

  [[nodiscard]] const PixelBox& region() const { return m_region; }
  [[nodiscard]] std::size_t binnedCount() const { return m_ids.size(); }

 private:
  struct Pass;
  void findFront(const Pass& pass, std::size_t chunks, const PointFootprint& footprint);
  void binVisible(const Pass& pass, std::size_t chunks, const ViewOptions& options);
  void binEvery(const Pass& pass, std::size_t chunks);
  [[nodiscard]] std::ptrdiff_t regionPixel(const PixelBox& grid, int px, int py) const;

  PixelBox m_region;
  std::size_t m_cloudSize = 0;
  // The bins: the points of region pixel p (row-major) are m_ids/m_depths[m_offsets[p], m_offsets[p + 1]).
  // Arrays of 2 MiB and more are mapped in huge pages: a new index for every camera would
  // otherwise pay a fault per fresh 4 KiB page.
  // Depths in float (metres; a depth range's test and the frustum's ends are that precise): 8 bytes
  // a binned point, not 12, an overview of 100 M points holding 25-40 M of them (issue 16).
  core::Array<std::uint32_t> m_offsets, m_ids;
  core::Array<float> m_depths;
  // Kept between builds.
  std::vector<std::uint32_t> m_candidates;  // ids projected, when not every point is
  core::Array<std::uint32_t> m_cursor;      // the next free place of each pixel's bin while binning
  // Per chunk of the points (one a thread): through, each pixel's count and then the chunk's
  // next place in its bin; visible only, the nearest depth anchored at each grid pixel and the
  // visible points found.
  std::vector<core::Array<std::uint32_t>> m_chunkCounts;
  std::vector<core::Array<float>> m_chunkFronts;
  struct Kept {
    std::uint32_t pixel, id;  // region pixel
    float depth;
  };
  std::vector<std::vector<Kept>> m_chunkKept;
  core::Array<float> m_front, m_farthestFront;  // visible only, per grid pixel
};

}  // namespace pcan::selection
