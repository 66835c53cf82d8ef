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

// A running minimum or maximum over the entries `before` back to `after` ahead along `lines`
// lines of `length` entries, in place (one direction of a box filter).
template <typename Pick>
void spread(std::vector<double>& values, std::size_t lines, std::size_t length, std::size_t lineStep, std::size_t step,
            int before, int after, Pick pick) {
  if (before == 0 && after == 0) return;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<double> line(length);
    for (std::size_t l = range.begin(); l < range.end(); ++l) {
      double* first = values.data() + l * lineStep;
      for (std::size_t i = 0; i < length; ++i) line[i] = first[i * step];
      for (std::size_t i = 0; i < length; ++i) {
        const std::size_t from = i >= static_cast<std::size_t>(before) ? i - static_cast<std::size_t>(before) : 0;
        const std::size_t to = std::min(length - 1, i + static_cast<std::size_t>(after));
        double m = line[from];
        for (std::size_t j = from + 1; j <= to; ++j) m = pick(m, line[j]);
        first[i * step] = m;
      }
    }
  });
}

}  // namespace

PointFootprint PointFootprint::of(double pointSizePx) {
  PointFootprint f;
  f.n = std::max(1, static_cast<int>(std::lround(std::isfinite(pointSizePx) ? std::min(pointSizePx, 1024.0) : 1.0)));
  f.before = f.n / 2;
  f.after = (f.n + 1) / 2 - 1;
  return f;
}

int PointFootprint::anchor(double coordinate) const {
  return static_cast<int>(std::floor(n % 2 == 0 ? coordinate + 0.5 : coordinate));
}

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
  const PointFootprint footprint = PointFootprint::of(options.pointSizePx);
  const int reach = options.visibleOnly ? footprint.n / 2 + 1 : 0;
  const PixelBox grid = m_region.grown(reach).intersection(viewport);
  project(Projector(camera, cloud), cloud, tree, grid, viewport, options.visibleOnly ? &footprint : nullptr, options);
  binByPixel(grid, options.visibleOnly);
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
                          const PixelBox& grid, const PixelBox& viewport, const PointFootprint* footprint,
                          const ViewOptions& options) {
  const bool everyPoint = grid.area() * 4 >= viewport.area();
  m_candidates.clear();
  if (!everyPoint) {
    tree.frustumQuery(projector.frustumOf(grid.x0 - 1.0, grid.y0 - 1.0, grid.x1 + 2.0, grid.y1 + 2.0), m_candidates);
    sortIds(m_candidates);
  }
  const std::size_t count = everyPoint ? cloud.pointCount() : m_candidates.size();
  m_candidatePixel.resize(count);
  m_candidateDepth.resize(count);
  m_candidateShift.resize(footprint ? count : 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      const std::uint32_t id = everyPoint ? static_cast<std::uint32_t>(i) : m_candidates[i];
      std::int32_t pixel = -1;
      if (!options.drawn(cloud, id)) {
        m_candidatePixel[i] = pixel;
        continue;
      }
      const auto s = projector.project(cloud.positions[id]);
      // Compared in double before the cast: near the eye plane projections are huge.
      if (s && s->x >= grid.x0 && s->x < grid.x1 + 1.0 && s->y >= grid.y0 && s->y < grid.y1 + 1.0) {
        const int px = static_cast<int>(std::floor(s->x)) - grid.x0, py = static_cast<int>(std::floor(s->y)) - grid.y0;
        pixel = py * grid.width() + px;
        m_candidateDepth[i] = s->depth;
        if (footprint) {
          // The anchor is the point's pixel or the next one right, below, or both.
          m_candidateShift[i] = static_cast<std::uint8_t>((footprint->anchor(s->x) - grid.x0 - px) |
                                                          ((footprint->anchor(s->y) - grid.y0 - py) << 1));
        }
      }
      m_candidatePixel[i] = pixel;
    }
  });
}

// A counting sort of the candidates by grid pixel; within a pixel they stay in id order. With
// the front: each point's anchor, and the nearest depth anchored at each grid pixel.
void ScreenIndex::binByPixel(const PixelBox& grid, bool withFront) {
  const std::size_t cells = grid.area();
  m_gridOffsets.assign(cells + 1, 0);
  for (const std::int32_t p : m_candidatePixel) {
    if (p >= 0) ++m_gridOffsets[static_cast<std::size_t>(p) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) m_gridOffsets[c + 1] += m_gridOffsets[c];
  m_gridIds.resize(m_gridOffsets[cells]);
  m_gridDepths.resize(m_gridOffsets[cells]);
  m_gridShifts.resize(withFront ? m_gridOffsets[cells] : 0);
  if (withFront) m_front.assign(cells, std::numeric_limits<double>::infinity());
  const bool everyPoint = m_candidates.empty();
  for (std::size_t i = 0; i < m_candidatePixel.size(); ++i) {
    const std::int32_t p = m_candidatePixel[i];
    if (p < 0) continue;
    const std::uint32_t k = m_gridOffsets[static_cast<std::size_t>(p)]++;  // now the start of the next pixel
    m_gridIds[k] = everyPoint ? static_cast<std::uint32_t>(i) : m_candidates[i];
    m_gridDepths[k] = m_candidateDepth[i];
    if (withFront) {
      const std::uint8_t shift = m_candidateShift[i];
      m_gridShifts[k] = shift;
      // An anchor past the grid's right or bottom edge is left out: at the viewport's edge its
      // footprint is partly off screen (keepVisible reads what is on it); elsewhere the grid
      // reaches beyond every pixel the region's visibility reads.
      const auto gw = static_cast<std::size_t>(grid.width());
      const std::size_t x = static_cast<std::size_t>(p) % gw + (shift & 1), y = static_cast<std::size_t>(p) / gw + (shift >> 1);
      if (x < gw && y < static_cast<std::size_t>(grid.height())) {
        double& front = m_front[y * gw + x];
        front = std::min(front, m_candidateDepth[i]);
      }
    }
  }
  for (std::size_t c = cells; c > 0; --c) m_gridOffsets[c] = m_gridOffsets[c - 1];
  m_gridOffsets[0] = 0;
}

// The front depth of every grid pixel (the nearest of the points whose footprint covers it), then
// the region's bins with only the points at most depthToleranceM behind it at one of their pixels.
void ScreenIndex::keepVisible(const PixelBox& grid, const ViewOptions& options) {
  const auto gw = static_cast<std::size_t>(grid.width()), gh = static_cast<std::size_t>(grid.height());
  const PointFootprint f = PointFootprint::of(options.pointSizePx);
  const auto nearer = [](double a, double b) { return std::min(a, b); };
  const auto farther = [](double a, double b) { return std::max(a, b); };
  // m_front holds the nearest depth anchored at each pixel; a pixel p is covered by the anchors
  // p - after .. p + before, so the box minimum over those is its front depth.
  spread(m_front, gh, gw, gw, 1, f.after, f.before, nearer);
  spread(m_front, gw, gh, 1, gw, f.after, f.before, nearer);
  // Then, at each anchor, the farthest front over its footprint: a point is visible when it is
  // within the tolerance of that.
  m_farthestFront = m_front;
  spread(m_farthestFront, gh, gw, gw, 1, f.before, f.after, farther);
  spread(m_farthestFront, gw, gh, 1, gw, f.before, f.after, farther);
  // A point whose anchor is past the grid (at the viewport's right or bottom edge): the farthest
  // front over the part of its footprint on the grid.
  const auto farthestFront = [&](std::size_t g, std::uint8_t shift) {
    const std::size_t ax = g % gw + (shift & 1), ay = g / gw + (shift >> 1);
    if (ax < gw && ay < gh) return m_farthestFront[ay * gw + ax];
    double far = -std::numeric_limits<double>::infinity();
    const auto [sx, sy] = std::pair{static_cast<std::ptrdiff_t>(ax), static_cast<std::ptrdiff_t>(ay)};
    for (std::ptrdiff_t y = std::max<std::ptrdiff_t>(0, sy - f.before); y <= sy + f.after; ++y) {
      for (std::ptrdiff_t x = std::max<std::ptrdiff_t>(0, sx - f.before); x <= sx + f.after; ++x) {
        if (static_cast<std::size_t>(x) < gw && static_cast<std::size_t>(y) < gh) {
          far = std::max(far, m_front[static_cast<std::size_t>(y) * gw + static_cast<std::size_t>(x)]);
        }
      }
    }
    return far;
  };
  const auto rw = static_cast<std::size_t>(m_region.width());
  const auto gridCell = [&](std::size_t row, std::size_t x) {
    return (row + static_cast<std::size_t>(m_region.y0 - grid.y0)) * gw + x + static_cast<std::size_t>(m_region.x0 - grid.x0);
  };
  // Two passes over the region's rows, as a counting sort: how many of each pixel stay, then them.
  const auto eachKept = [&](std::size_t row, auto&& keep) {
    for (std::size_t x = 0; x < rw; ++x) {
      const std::size_t g = gridCell(row, x);
      for (std::uint32_t k = m_gridOffsets[g]; k < m_gridOffsets[g + 1]; ++k) {
        if (m_gridDepths[k] <= farthestFront(g, m_gridShifts[k]) + options.depthToleranceM) keep(row * rw + x, k);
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
