#include "selection/screen_index.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>

#include "core/point_flags.h"
#include "selection/sort_ids.h"

namespace pcan::selection {

namespace {

constexpr std::size_t kGrain = 1 << 14;
// A few chunks of points a thread: the threads that finish first take the rest.
constexpr int kChunksPerThread = 2;

// A running minimum or maximum over the entries `before` back to `after` ahead along `lines`
// lines of `length` entries, in place (one direction of a box filter).
template <typename Values, typename Pick>
void spread(Values& values, std::size_t lines, std::size_t length, std::size_t lineStep, std::size_t step,
            int before, int after, Pick pick) {
  if (before == 0 && after == 0) return;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 16), [&](const tbb::blocked_range<std::size_t>& range) {
    std::vector<typename Values::value_type> line(length);
    for (std::size_t l = range.begin(); l < range.end(); ++l) {
      auto* first = values.data() + l * lineStep;
      for (std::size_t i = 0; i < length; ++i) line[i] = first[i * step];
      for (std::size_t i = 0; i < length; ++i) {
        const std::size_t from = i >= static_cast<std::size_t>(before) ? i - static_cast<std::size_t>(before) : 0;
        const std::size_t to = std::min(length - 1, i + static_cast<std::size_t>(after));
        auto m = line[from];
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

std::optional<std::pair<double, double>> frustumDepths(const ScreenSelection& selection, double defaultDepthM) {
  if (selection.ids.empty()) return std::nullopt;
  const double near = selection.nearestDepth;
  return std::pair{near, selection.farthestDepth > near ? selection.farthestDepth : near + defaultDepthM};
}

// One pass over the points a build looks at, on all cores: each drawn one that projects into the
// grid is visited with its screen position and its grid pixel. Every pass projects the points
// again: cheaper than writing and reading back 13 bytes a point between passes, and it needs no
// memory per point of the cloud.
struct ScreenIndex::Pass {
  const Projector& projector;
  const core::PointCloud& cloud;
  const ViewOptions& options;
  PixelBox grid;
  std::span<const std::uint32_t> candidates;  // empty: every point
  core::ProgressSink* progress;
  mutable std::atomic<bool> cancelled{false};

  [[nodiscard]] std::size_t count() const { return candidates.empty() ? cloud.pointCount() : candidates.size(); }

  // The points in `chunks` fixed consecutive parts, the same in every such pass: chunk c's are
  // visited in order by visitorOfChunk(c) on one thread.
  template <typename VisitorOfChunk>
  void runChunks(std::size_t chunks, VisitorOfChunk visitorOfChunk) const {
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      auto visit = visitorOfChunk(c);
      const std::size_t begin = count() * c / chunks, end = count() * (c + 1) / chunks;
      for (std::size_t first = begin; first < end && !stopped(); first += kGrain) {
        visitRange(first, std::min(end, first + kGrain), visit);
      }
    });
  }

 private:
  [[nodiscard]] bool stopped() const {
    if (cancelled.load(std::memory_order_relaxed)) return true;
    if (!core::cancelRequested(progress)) return false;
    cancelled = true;
    return true;
  }

  template <typename Visit>
  void visitRange(std::size_t begin, std::size_t end, Visit&& visit) const {
    constexpr std::size_t kBatch = 256;
    double xs[kBatch], ys[kBatch], depths[kBatch];
    for (std::size_t first = begin; first < end; first += kBatch) {
      const std::size_t n = std::min(kBatch, end - first);
      const auto idOf = [&](std::size_t k) {
        return candidates.empty() ? static_cast<std::uint32_t>(first + k) : candidates[first + k];
      };
      projector.projectBatch(n, [&](std::size_t k) { return cloud.positions[idOf(k)]; }, xs, ys, depths);
      for (std::size_t k = 0; k < n; ++k) {
        // Compared in double before the cast: near the eye plane projections are huge. A point
        // behind the camera or clipped has x NaN.
        const double x = xs[k], y = ys[k];
        if (!(x >= grid.x0 && x < grid.x1 + 1.0 && y >= grid.y0 && y < grid.y1 + 1.0)) continue;
        const std::uint32_t id = idOf(k);
        if (!options.drawn(cloud, id)) continue;
        // x and y are at least grid.x0 and grid.y0, which are not negative: the cast is the floor.
        visit(id, ScreenPoint{x, y, depths[k]}, static_cast<int>(x) - grid.x0, static_cast<int>(y) - grid.y0);
      }
    }
  }
};

void ScreenIndex::releasePointMemory() {
  m_region = {};
  m_offsets.assign(1, 0);
  core::Array<std::uint32_t>().swap(m_ids);
  core::Array<float>().swap(m_depths);
  std::vector<std::uint32_t>().swap(m_candidates);
}

core::Status ScreenIndex::build(const Camera& camera, const core::PointCloud& cloud, const spatial::Octree& tree,
                                const ViewOptions& options, std::optional<PixelBox> region,
                                core::ProgressSink* progress) {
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
  const Projector projector(camera, cloud);
  // A view of most of the screen projects every point (cheaper than asking the octree which); a
  // smaller window asks the octree, one pixel wider than the window against float rounding, and
  // reads the candidates in id order, which the prefetcher follows.
  m_candidates.clear();
  if (grid.area() * 4 < viewport.area()) {
    tree.frustumQuery(projector.frustumOf(grid.x0 - 1.0, grid.y0 - 1.0, grid.x1 + 2.0, grid.y1 + 2.0), m_candidates);
    sortUniqueIds(m_candidates, cloud.pointCount());
    if (m_candidates.empty()) return {};
  }
  const Pass pass{projector, cloud, options, grid, m_candidates, progress};
  // A fixed part of the points per thread, the same in every pass: each works on its own arrays,
  // with no atomic operation per point, and the results come in id order.
  const std::size_t chunks = std::clamp<std::size_t>(
      static_cast<std::size_t>(kChunksPerThread * tbb::this_task_arena::max_concurrency()), 1,
      std::max<std::size_t>(1, pass.count() / kGrain));
  if (options.visibleOnly) {
    findFront(pass, chunks, footprint);
    if (!pass.cancelled) binVisible(pass, chunks, options);
  } else {
    binEvery(pass, chunks);
  }
  if (pass.cancelled) {
    m_offsets.assign(m_region.area() + 1, 0);
    m_ids.clear();
    m_depths.clear();
    for (std::vector<Kept>& kept : m_chunkKept) std::vector<Kept>().swap(kept);
    return core::makeError(core::ErrorCode::Cancelled, "screen index: cancelled");
  }
  return {};
}

// The front depth of every grid pixel: the nearest of the points whose footprint covers it. First
// the nearest depth anchored at each pixel (each chunk its own, then the nearest of those), then,
// since a pixel p is covered by the anchors p - after .. p + before, the box minimum over those;
// and at each anchor the farthest front over its footprint, which a point must be within the
// tolerance of to be visible.
void ScreenIndex::findFront(const Pass& pass, std::size_t chunks, const PointFootprint& f) {
  const auto gw = static_cast<std::size_t>(pass.grid.width()), gh = static_cast<std::size_t>(pass.grid.height());
  constexpr float kNone = std::numeric_limits<float>::infinity();
  m_chunkFronts.resize(chunks);
  pass.runChunks(chunks, [&](std::size_t c) {
    m_chunkFronts[c].assign(gw * gh, kNone);
    return [&, front = m_chunkFronts[c].data()](std::uint32_t, const ScreenPoint& s, int, int) {
      // An anchor past the grid's right or bottom edge is left out: at the viewport's edge its
      // footprint is partly off screen (binVisible reads what is on it); elsewhere the grid
      // reaches beyond every pixel the region's visibility reads.
      const auto ax = static_cast<std::size_t>(f.anchor(s.x) - pass.grid.x0);
      const auto ay = static_cast<std::size_t>(f.anchor(s.y) - pass.grid.y0);
      if (ax < gw && ay < gh) front[ay * gw + ax] = std::min(front[ay * gw + ax], static_cast<float>(s.depth));
    };
  });
  if (pass.cancelled) return;
  m_front.resize(gw * gh);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, gw * gh, kGrain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p < r.end(); ++p) {
      float nearest = kNone;
      for (const core::Array<float>& front : m_chunkFronts) nearest = std::min(nearest, front[p]);
      m_front[p] = nearest;
    }
  });
  const auto nearer = [](float a, float b) { return std::min(a, b); };
  const auto farther = [](float a, float b) { return std::max(a, b); };
  spread(m_front, gh, gw, gw, 1, f.after, f.before, nearer);
  spread(m_front, gw, gh, 1, gw, f.after, f.before, nearer);
  m_farthestFront.assign(m_front.begin(), m_front.end());
  spread(m_farthestFront, gh, gw, gw, 1, f.before, f.after, farther);
  spread(m_farthestFront, gw, gh, 1, gw, f.before, f.after, farther);
}

// The region pixel (row-major) of a point at grid pixel (px, py), or -1 outside the region.
std::ptrdiff_t ScreenIndex::regionPixel(const PixelBox& grid, int px, int py) const {
  const int x = px - (m_region.x0 - grid.x0), y = py - (m_region.y0 - grid.y0);
  if (x < 0 || y < 0 || x >= m_region.width() || y >= m_region.height()) return -1;
  return static_cast<std::ptrdiff_t>(y) * m_region.width() + x;
}

// Visible only: each chunk keeps the points within depthToleranceM of the farthest front over
// their footprint, then a counting sort puts them in the bins. Only those are kept (12 bytes
// each while binning, given back after): the points of the surfaces in front, a part of the cloud (a quarter of it
// in bench_scale's overview of 100 M points, a seventh at 5 M).
void ScreenIndex::binVisible(const Pass& pass, std::size_t chunks, const ViewOptions& options) {
  const PixelBox& grid = pass.grid;
  const auto gw = static_cast<std::size_t>(grid.width()), gh = static_cast<std::size_t>(grid.height());
  const PointFootprint f = PointFootprint::of(options.pointSizePx);
  // At an anchor past the grid (the viewport's right or bottom edge): the farthest front over
  // the part of its footprint on the grid.
  const auto farthestFront = [&](std::size_t ax, std::size_t ay) {
    if (ax < gw && ay < gh) return m_farthestFront[ay * gw + ax];
    float far = -std::numeric_limits<float>::infinity();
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
  m_chunkKept.resize(chunks);
  pass.runChunks(chunks, [&](std::size_t c) {
    m_chunkKept[c].clear();
    return [&, kept = &m_chunkKept[c]](std::uint32_t id, const ScreenPoint& s, int px, int py) {
      const std::ptrdiff_t p = regionPixel(grid, px, py);
      if (p < 0) return;
      const auto ax = static_cast<std::size_t>(f.anchor(s.x) - grid.x0), ay = static_cast<std::size_t>(f.anchor(s.y) - grid.y0);
      if (s.depth <= static_cast<double>(farthestFront(ax, ay)) + options.depthToleranceM) {
        kept->push_back({static_cast<std::uint32_t>(p), id, static_cast<float>(s.depth)});
      }
    };
  });
  if (pass.cancelled) return;
  for (const std::vector<Kept>& kept : m_chunkKept) {
    for (const Kept& k : kept) ++m_offsets[k.pixel + 1];
  }
  for (std::size_t p = 0; p + 1 < m_offsets.size(); ++p) m_offsets[p + 1] += m_offsets[p];
  m_ids.resize(m_offsets.back());
  m_depths.resize(m_offsets.back());
  m_cursor.assign(m_offsets.begin(), m_offsets.end() - 1);
  for (std::vector<Kept>& kept : m_chunkKept) {
    for (const Kept& k : kept) {
      const std::uint32_t at = m_cursor[k.pixel]++;
      m_ids[at] = k.id;
      m_depths[at] = k.depth;
    }
    // Given back: at 100 M points an overview keeps 25 M points, 300 MB of these.
    std::vector<Kept>().swap(kept);
  }
}

// Every point, at every depth: a counting sort in two passes. Each chunk counts its points per
// pixel, which gives it its own place in each pixel's bin, and then puts its points there.
void ScreenIndex::binEvery(const Pass& pass, std::size_t chunks) {
  const PixelBox& grid = pass.grid;
  const std::size_t pixels = m_region.area();
  m_chunkCounts.resize(chunks);
  pass.runChunks(chunks, [&](std::size_t c) {
    m_chunkCounts[c].assign(pixels, 0);
    return [&, counts = m_chunkCounts[c].data()](std::uint32_t, const ScreenPoint&, int px, int py) {
      if (const std::ptrdiff_t p = regionPixel(grid, px, py); p >= 0) ++counts[p];
    };
  });
  if (pass.cancelled) return;
  // Each pixel's bin, then in it each chunk's start (kept in its counts).
  for (std::size_t p = 0; p < pixels; ++p) {
    std::uint32_t at = m_offsets[p];
    for (core::Array<std::uint32_t>& counts : m_chunkCounts) {
      const std::uint32_t n = counts[p];
      counts[p] = at;
      at += n;
    }
    m_offsets[p + 1] = at;
  }
  m_ids.resize(m_offsets.back());
  m_depths.resize(m_offsets.back());
  pass.runChunks(chunks, [&](std::size_t c) {
    return [&, next = m_chunkCounts[c].data()](std::uint32_t id, const ScreenPoint& s, int px, int py) {
      if (const std::ptrdiff_t p = regionPixel(grid, px, py); p >= 0) {
        const std::uint32_t k = next[p]++;
        m_ids[k] = id;
        m_depths[k] = static_cast<float>(s.depth);
      }
    };
  });
}

void ScreenIndex::select(std::span<const PixelSpan> spans, const DepthRange& depth, ScreenSelection& into) const {
  into.ids.clear();
  into.nearestDepth = into.farthestDepth = 0;
  // A bit a point, read out in order: the answer comes sorted without a sort.
  core::ScopedPointFlags marks(m_cloudSize);
  const double lowest = depth ? depth->first : -std::numeric_limits<double>::infinity();
  const double highest = depth ? depth->second : std::numeric_limits<double>::infinity();
  double nearest = std::numeric_limits<double>::infinity(), farthest = -nearest;
  std::size_t marked = 0;
  std::uint32_t lowestId = std::numeric_limits<std::uint32_t>::max(), highestId = 0;
  const auto rw = static_cast<std::size_t>(m_region.width());
  for (const PixelSpan& s : spans) {
    const int x0 = std::max(s.x0, m_region.x0), x1 = std::min(s.x1, m_region.x1 + 1);
    if (s.y < m_region.y0 || s.y > m_region.y1 || x0 >= x1) continue;
    const std::size_t row = static_cast<std::size_t>(s.y - m_region.y0) * rw;
    const std::uint32_t end = m_offsets[row + static_cast<std::size_t>(x1 - m_region.x0)];
    for (std::uint32_t k = m_offsets[row + static_cast<std::size_t>(x0 - m_region.x0)]; k < end; ++k) {
      const double d = m_depths[k];
      if (!(d >= lowest && d <= highest)) continue;
      const std::uint32_t id = m_ids[k];  // in one bin only: set once
      marks->set(id);
      lowestId = std::min(lowestId, id);
      highestId = std::max(highestId, id);
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
      ++marked;
    }
  }
  if (marked == 0) return;
  // Grown by half again when it must grow: a drag's shape grows a little every move, and each new
  // block is fresh pages (13 M points at 100 M: 0.2 s).
  if (marked > into.ids.capacity()) into.ids.reserve(std::max(marked, into.ids.capacity() * 3 / 2));
  into.ids.resize(marked);
  marks->drain(lowestId, highestId, into.ids.data());
  into.nearestDepth = nearest;
  into.farthestDepth = farthest;
}

ScreenSelection ScreenIndex::select(std::span<const PixelSpan> spans, const DepthRange& depth) const {
  ScreenSelection result;
  select(spans, depth, result);
  return result;
}

void ScreenIndex::rectangle(double x0, double y0, double x1, double y1, const DepthRange& depth,
                            ScreenSelection& into) const {
  std::vector<PixelSpan> spans;
  rectangleSpans(x0, y0, x1, y1, m_region, spans);
  select(spans, depth, into);
}

void ScreenIndex::lasso(std::span<const Eigen::Vector2d> polygon, const DepthRange& depth,
                        ScreenSelection& into) const {
  std::vector<PixelSpan> spans;
  polygonSpans(polygon, m_region, spans);
  select(spans, depth, into);
}

void ScreenIndex::brush(std::span<const Eigen::Vector2d> path, double radiusPx, const DepthRange& depth,
                        ScreenSelection& into) const {
  std::vector<PixelSpan> spans;
  strokeSpans(path, radiusPx, m_region, spans);
  select(spans, depth, into);
}

ScreenSelection ScreenIndex::rectangle(double x0, double y0, double x1, double y1, const DepthRange& depth) const {
  ScreenSelection result;
  rectangle(x0, y0, x1, y1, depth, result);
  return result;
}

ScreenSelection ScreenIndex::lasso(std::span<const Eigen::Vector2d> polygon, const DepthRange& depth) const {
  ScreenSelection result;
  lasso(polygon, depth, result);
  return result;
}

ScreenSelection ScreenIndex::brush(std::span<const Eigen::Vector2d> path, double radiusPx,
                                   const DepthRange& depth) const {
  ScreenSelection result;
  brush(path, radiusPx, depth, result);
  return result;
}

}  // namespace pcan::selection
