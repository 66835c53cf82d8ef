#include "selection/screen_index.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

constexpr std::size_t kGrain = 1 << 14;

// A running minimum over 2r + 1 entries along `lines` lines of `length` entries, in place: the
// depth a point of size 2r + 1 pixels leaves on its neighbours, one direction at a time.
void spreadMinimum(std::vector<double>& values, std::size_t lines, std::size_t length, std::size_t lineStep,
                   std::size_t step, int r) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<double> line(length);
    for (std::size_t l = range.begin(); l < range.end(); ++l) {
      double* first = values.data() + l * lineStep;
      for (std::size_t i = 0; i < length; ++i) line[i] = first[i * step];
      for (std::size_t i = 0; i < length; ++i) {
        const std::size_t from = i >= static_cast<std::size_t>(r) ? i - r : 0;
        const std::size_t to = std::min(length - 1, i + r);
        double m = line[from];
        for (std::size_t j = from + 1; j <= to; ++j) m = std::min(m, line[j]);
        first[i * step] = m;
      }
    }
  });
}

}  // namespace

std::optional<std::pair<double, double>> frustumDepths(const ScreenSelection& selection, double defaultDepthM) {
  if (selection.ids.empty()) return std::nullopt;
  const double near = selection.nearestDepth;
  return std::pair{near, selection.farthestDepth > near ? selection.farthestDepth : near + defaultDepthM};
}

core::Status ScreenIndex::build(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                                const ViewOptions& options, std::optional<PixelBox> region) {
  if (auto s = camera.validate(); !s) return s;
  const PixelBox viewport{0, 0, camera.width - 1, camera.height - 1};
  m_region = region ? region->intersection(viewport) : viewport;
  m_cloudSize = cloud.pointCount();
  m_offsets.assign(m_region.area() + 1, 0);
  m_ids.clear();
  m_depths.clear();
  if (m_region.empty()) return {};
  // Occluders just outside the region can still cover its pixels: look as far as a point's half
  // size beyond it.
  const int reach =
      options.visibleOnly ? static_cast<int>(std::ceil(std::max(0.0, options.pointSizePx) / 2)) + 1 : 0;
  const PixelBox grid = m_region.grown(reach).intersection(viewport);
  project(Projector(camera, cloud), cloud, tree, grid, viewport);
  binByPixel(grid);
  if (options.visibleOnly) {
    keepVisible(grid, options);
  } else {  // reach 0: the grid is the region
    m_offsets.swap(m_gridOffsets);
    m_ids.swap(m_gridIds);
    m_depths.swap(m_gridDepths);
  }
  return {};
}

// Every candidate's grid pixel (-1 when outside it or clipped) and depth, in double on all cores.
// A view of most of the screen projects every point (cheaper than asking the octree which); a
// smaller window asks the octree, one pixel wider than the window against float rounding, and
// reads the candidates in id order, which the prefetcher follows.
void ScreenIndex::project(const Projector& projector, const core::PointCloud& cloud, const spatial::Octree& tree,
                          const PixelBox& grid, const PixelBox& viewport) {
  const bool everyPoint = grid.area() * 4 >= viewport.area();
  m_candidates.clear();
  if (!everyPoint) {
    tree.frustumQuery(projector.frustumOf(grid.x0 - 1.0, grid.y0 - 1.0, grid.x1 + 2.0, grid.y1 + 2.0), m_candidates);
    sortIds(m_candidates);
  }
  const std::size_t count = everyPoint ? cloud.pointCount() : m_candidates.size();
  m_candidatePixel.resize(count);
  m_candidateDepth.resize(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const std::uint32_t id = everyPoint ? static_cast<std::uint32_t>(i) : m_candidates[i];
      const auto s = projector.project(cloud.positions[id]);
      std::int32_t pixel = -1;
      // Compared in double before the cast: near the eye plane projections are huge.
      if (s && s->x >= grid.x0 && s->x < grid.x1 + 1.0 && s->y >= grid.y0 && s->y < grid.y1 + 1.0) {
        const int px = static_cast<int>(std::floor(s->x)) - grid.x0, py = static_cast<int>(std::floor(s->y)) - grid.y0;
        pixel = py * grid.width() + px;
        m_candidateDepth[i] = s->depth;
      }
      m_candidatePixel[i] = pixel;
    }
  });
}

// A counting sort of the candidates by grid pixel; within a pixel they stay in id order.
void ScreenIndex::binByPixel(const PixelBox& grid) {
  const std::size_t cells = grid.area();
  m_gridOffsets.assign(cells + 1, 0);
  for (const std::int32_t p : m_candidatePixel) {
    if (p >= 0) ++m_gridOffsets[static_cast<std::size_t>(p) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) m_gridOffsets[c + 1] += m_gridOffsets[c];
  m_gridIds.resize(m_gridOffsets[cells]);
  m_gridDepths.resize(m_gridOffsets[cells]);
  const bool everyPoint = m_candidates.empty();
  for (std::size_t i = 0; i < m_candidatePixel.size(); ++i) {
    const std::int32_t p = m_candidatePixel[i];
    if (p < 0) continue;
    const std::uint32_t k = m_gridOffsets[static_cast<std::size_t>(p)]++;  // now the start of the next pixel
    m_gridIds[k] = everyPoint ? static_cast<std::uint32_t>(i) : m_candidates[i];
    m_gridDepths[k] = m_candidateDepth[i];
  }
  for (std::size_t c = cells; c > 0; --c) m_gridOffsets[c] = m_gridOffsets[c - 1];
  m_gridOffsets[0] = 0;
}

// The front depth of every grid pixel, then the region's bins with only the points at most
// depthToleranceM behind it.
void ScreenIndex::keepVisible(const PixelBox& grid, const ViewOptions& options) {
  const std::size_t cells = grid.area();
  const auto gw = static_cast<std::size_t>(grid.width()), gh = static_cast<std::size_t>(grid.height());
  m_front.resize(cells);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c < r.end(); ++c) {
      double front = std::numeric_limits<double>::infinity();
      for (std::uint32_t k = m_gridOffsets[c]; k < m_gridOffsets[c + 1]; ++k) front = std::min(front, m_gridDepths[k]);
      m_front[c] = front;
    }
  });
  const int radius = static_cast<int>(std::floor(std::max(0.0, options.pointSizePx) / 2));
  if (radius > 0) {
    spreadMinimum(m_front, gh, gw, gw, 1, radius);
    spreadMinimum(m_front, gw, gh, 1, gw, radius);
  }
  const auto rw = static_cast<std::size_t>(m_region.width());
  const auto gridCell = [&](std::size_t row, std::size_t x) {
    return (row + static_cast<std::size_t>(m_region.y0 - grid.y0)) * gw + x + static_cast<std::size_t>(m_region.x0 - grid.x0);
  };
  // Two passes over the region's rows, as a counting sort: how many of each pixel stay, then them.
  const auto eachKept = [&](std::size_t row, auto&& keep) {
    for (std::size_t x = 0; x < rw; ++x) {
      const std::size_t g = gridCell(row, x);
      const double limit = m_front[g] + options.depthToleranceM;
      for (std::uint32_t k = m_gridOffsets[g]; k < m_gridOffsets[g + 1]; ++k) {
        if (m_gridDepths[k] <= limit) keep(row * rw + x, k);
      }
    }
  };
  const auto rows = static_cast<std::size_t>(m_region.height());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 8), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t row = r.begin(); row < r.end(); ++row) {
      eachKept(row, [&](std::size_t p, std::uint32_t) { ++m_offsets[p + 1]; });
    }
  });
  for (std::size_t p = 0; p + 1 < m_offsets.size(); ++p) m_offsets[p + 1] += m_offsets[p];
  m_ids.resize(m_offsets.back());
  m_depths.resize(m_offsets.back());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 8), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t row = r.begin(); row < r.end(); ++row) {
      std::uint32_t out = m_offsets[row * rw];
      eachKept(row, [&](std::size_t, std::uint32_t k) {
        m_ids[out] = m_gridIds[k];
        m_depths[out] = m_gridDepths[k];
        ++out;
      });
    }
  });
}

ScreenSelection ScreenIndex::select(std::span<const PixelSpan> spans, const DepthRange& depth) const {
  // One bit per point, read out in order: the answer comes sorted without a sort. Kept per thread.
  thread_local std::vector<std::uint64_t> marksOfThisThread;
  std::vector<std::uint64_t>& marks = marksOfThisThread;
  marks.assign((m_cloudSize + 63) / 64, 0);
  const double lowest = depth ? depth->first : -std::numeric_limits<double>::infinity();
  const double highest = depth ? depth->second : std::numeric_limits<double>::infinity();
  double nearest = std::numeric_limits<double>::infinity(), farthest = -nearest;
  std::size_t marked = 0;
  const auto rw = static_cast<std::size_t>(m_region.width());
  for (const PixelSpan& s : spans) {
    const int x0 = std::max(s.x0, m_region.x0), x1 = std::min(s.x1, m_region.x1 + 1);
    if (s.y < m_region.y0 || s.y > m_region.y1 || x0 >= x1) continue;
    const std::size_t row = static_cast<std::size_t>(s.y - m_region.y0) * rw;
    const std::uint32_t end = m_offsets[row + static_cast<std::size_t>(x1 - m_region.x0)];
    for (std::uint32_t k = m_offsets[row + static_cast<std::size_t>(x0 - m_region.x0)]; k < end; ++k) {
      const double d = m_depths[k];
      if (!(d >= lowest && d <= highest)) continue;
      marks[m_ids[k] >> 6] |= std::uint64_t{1} << (m_ids[k] & 63);
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
      ++marked;
    }
  }
  ScreenSelection result;
  if (marked == 0) return result;
  result.ids.reserve(marked);
  for (std::size_t w = 0; w < marks.size(); ++w) {
    for (std::uint64_t bits = marks[w]; bits != 0; bits &= bits - 1) {
      result.ids.push_back(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(bits))));
    }
  }
  result.nearestDepth = nearest;
  result.farthestDepth = farthest;
  return result;
}

ScreenSelection ScreenIndex::rectangle(double x0, double y0, double x1, double y1, const DepthRange& depth) const {
  std::vector<PixelSpan> spans;
  rectangleSpans(x0, y0, x1, y1, m_region, spans);
  return select(spans, depth);
}

ScreenSelection ScreenIndex::lasso(std::span<const Eigen::Vector2d> polygon, const DepthRange& depth) const {
  std::vector<PixelSpan> spans;
  polygonSpans(polygon, m_region, spans);
  return select(spans, depth);
}

ScreenSelection ScreenIndex::brush(std::span<const Eigen::Vector2d> path, double radiusPx,
                                   const DepthRange& depth) const {
  std::vector<PixelSpan> spans;
  strokeSpans(path, radiusPx, m_region, spans);
  return select(spans, depth);
}

}  // namespace pcan::selection
