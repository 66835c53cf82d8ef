// TBB first: its headers name a member emit(), which Qt's emit macro would break.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "gui/panorama/panorama_picture.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/labelling.h"

namespace pcan::gui {

namespace {

constexpr std::uint32_t kSelectionRgb = 0xFFD800;
constexpr float kGroupBlend = 0.5f, kSelectionBlend = 0.6f;

std::uint32_t rgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return 0xFF000000u | (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
}

std::uint32_t blend(std::uint32_t under, std::uint32_t over, float t) {
  auto channel = [&](int shift) {
    const float a = static_cast<float>((under >> shift) & 0xFF), b = static_cast<float>((over >> shift) & 0xFF);
    return static_cast<std::uint32_t>(a + t * (b - a) + 0.5f) << shift;
  };
  return 0xFF000000u | channel(16) | channel(8) | channel(0);
}

// Elevation and azimuth of each sampled valid pixel's point, seen from its scanner.
struct Direction {
  std::uint32_t row, col;
  double elevation, azimuth;
};

std::vector<Direction> sampleDirections(const core::Dataset& d, const core::PanoramicMap& m) {
  std::vector<Direction> out;
  const std::uint64_t n = m.pixelCount();
  const std::uint64_t step = std::max<std::uint64_t>(1, n / 20000);
  const Eigen::Vector3d x = m.axes.row(0).transpose(), y = m.axes.row(1).transpose(), z = m.axes.row(2).transpose();
  for (std::uint64_t p = 0; p < n; p += step) {
    const std::int32_t point = m.pointIndex[p];
    if (point == core::kInvalidPoint) continue;
    const Eigen::Vector3d v = d.cloud.globalPosition(static_cast<std::size_t>(point)) - m.viewpoint;
    if (v.norm() <= 0) continue;
    out.push_back({static_cast<std::uint32_t>(p / m.cols), static_cast<std::uint32_t>(p % m.cols),
                   std::asin(std::clamp(v.dot(z) / v.norm(), -1.0, 1.0)), std::atan2(v.dot(y), v.dot(x))});
  }
  return out;
}

}  // namespace

PanoramaLayout uprightLayout(const core::Dataset& dataset, std::size_t map) {
  const core::PanoramicMap& m = dataset.maps[map];
  const std::vector<Direction> dirs = sampleDirections(dataset, m);
  // Up: does elevation grow with the row? (the slope's sign of a least-squares line)
  double meanRow = 0, meanElevation = 0;
  for (const Direction& d : dirs) meanRow += d.row, meanElevation += d.elevation;
  if (!dirs.empty()) meanRow /= static_cast<double>(dirs.size()), meanElevation /= static_cast<double>(dirs.size());
  double covariance = 0;
  for (const Direction& d : dirs) covariance += (d.row - meanRow) * (d.elevation - meanElevation);
  // Right: does azimuth grow with the column? Votes of samples in one row, a few columns apart
  // (wrapped differences, so the seam behind the scanner does not count the wrong way).
  double votes = 0;
  for (std::size_t i = 1; i < dirs.size(); ++i) {
    if (dirs[i].row != dirs[i - 1].row || dirs[i].col == dirs[i - 1].col) continue;
    const double turn = std::remainder(dirs[i].azimuth - dirs[i - 1].azimuth, 2 * std::numbers::pi);
    votes += (turn > 0) == (dirs[i].col > dirs[i - 1].col) ? 1 : -1;
  }
  // Row 0 is the picture's top; the highest rows go there when elevation grows with the row.
  // Looking out from the scanner, azimuth (counter-clockwise from above) falls to the right.
  return {covariance > 0, votes > 0};
}

PanoramaPicture::PanoramaPicture(const core::Dataset& dataset, std::size_t map)
    : m_dataset(&dataset),
      m_map(&dataset.maps[map]),
      m_mapIndex(static_cast<std::uint16_t>(map)),
      m_layout(uprightLayout(dataset, map)),
      m_pixels(m_map->pixelCount()),
      m_selected(m_map->pixelCount(), false) {
  float highest = 0;
  for (float v : m_map->intensity) {
    if (std::isfinite(v)) highest = std::max(highest, v);
  }
  m_intensityScale = highest > 1 ? 1 / highest : 1;  // PTX intensities are [0, 1] or integers
}

std::uint32_t PanoramaPicture::mapPixelAt(std::uint32_t x, std::uint32_t y) const {
  const std::uint32_t row = m_layout.flipRows ? m_map->rows - 1 - y : y;
  const std::uint32_t col = m_layout.flipCols ? m_map->cols - 1 - x : x;
  return row * m_map->cols + col;
}

std::pair<std::uint32_t, std::uint32_t> PanoramaPicture::pictureOf(std::uint32_t mapPixel) const {
  const std::uint32_t row = mapPixel / m_map->cols, col = mapPixel % m_map->cols;
  return {m_layout.flipCols ? m_map->cols - 1 - col : col, m_layout.flipRows ? m_map->rows - 1 - row : row};
}

std::uint32_t PanoramaPicture::colourOf(std::uint32_t mapPixel, std::uint32_t row, std::uint32_t col,
                                        std::span<const std::uint32_t> pointGroups) const {
  const core::PanoramicMap& m = *m_map;
  const std::int32_t point = m.pointIndex[mapPixel];
  std::uint32_t colour;
  std::uint32_t group = core::kNoGroup;
  if (point == core::kInvalidPoint) {
    colour = ((row / 8 + col / 8) % 2) ? rgb(38, 34, 48) : rgb(58, 52, 70);
    if (!m_invalidPixelGroup.empty()) {
      const auto it = m_invalidPixelGroup.find(mapPixel);
      if (it != m_invalidPixelGroup.end()) group = it->second;
    }
  } else {
    if (m.hasColour) {
      const core::Rgb8 c = m.colours[mapPixel];
      colour = rgb(c.r, c.g, c.b);
    } else {
      const float v = std::clamp(m.intensity[mapPixel] * m_intensityScale, 0.0f, 1.0f);
      const auto g = static_cast<std::uint8_t>(v * 255 + 0.5f);
      colour = rgb(g, g, g);
    }
    group = pointGroups[static_cast<std::size_t>(point)];
  }
  if (group < m_groupColour.size() && m_groupColour[group] != 0) colour = blend(colour, m_groupColour[group], kGroupBlend);
  if (m_selected[mapPixel]) colour = blend(colour, 0xFF000000u | kSelectionRgb, kSelectionBlend);
  return colour;
}

void PanoramaPicture::drawPixel(std::uint32_t mapPixel, const annotation::Annotation& annotation) {
  const std::uint32_t row = mapPixel / m_map->cols, col = mapPixel % m_map->cols;
  const auto [x, y] = pictureOf(mapPixel);
  m_pixels[std::size_t{y} * m_map->cols + x] = colourOf(mapPixel, row, col, annotation.pointGroups());
}

void PanoramaPicture::collectGroups(const annotation::Annotation& annotation) {
  m_groupColour.assign(annotation.nextGroupId(), 0);
  m_invalidPixelGroup.clear();
  for (const auto& [id, g] : annotation.groups()) {
    const core::Rgb8 c = m_colours.colourOf(g.attributes);
    if (id < m_groupColour.size() && g.attributes.visible) m_groupColour[id] = rgb(c.r, c.g, c.b);
    for (const core::InvalidPixelRef& p : g.invalidPixels) {
      if (p.map == m_mapIndex && p.pixel < m_map->pixelCount()) m_invalidPixelGroup[static_cast<std::uint32_t>(p.pixel)] = id;
    }
  }
}

void PanoramaPicture::redrawAll(const annotation::Annotation& annotation, const document::TemporarySelection& selection) {
  std::fill(m_selected.begin(), m_selected.end(), false);
  const core::PointCloud& cloud = m_dataset->cloud;
  for (std::uint32_t p : selection.points) {
    if (cloud.hasScanGrid() && cloud.scanIndex[p] == m_mapIndex) m_selected[cloud.row[p] * m_map->cols + cloud.col[p]] = true;
  }
  for (const core::InvalidPixelRef& p : selection.pixels) {
    if (p.map == m_mapIndex && p.pixel < m_selected.size()) m_selected[p.pixel] = true;
  }
  collectGroups(annotation);
  drawEveryPixel(annotation);
}

QImage PanoramaPicture::shrunk(int targetWidth, int targetHeight) const {
  // Each target pixel the mean of the block of picture pixels it covers (a box filter): as
  // smooth as Qt's SmoothTransformation, on every core, and 10x faster on a 6 000 x 3 000 map,
  // which is redrawn so after every edit.
  QImage out(std::max(targetWidth, 1), std::max(targetHeight, 1), QImage::Format_RGB32);
  const auto sw = static_cast<std::uint64_t>(width()), sh = static_cast<std::uint64_t>(height());
  const auto tw = static_cast<std::uint64_t>(out.width()), th = static_cast<std::uint64_t>(out.height());
  tbb::parallel_for(tbb::blocked_range<int>(0, out.height(), 8), [&](const auto& rows) {
    for (int ty = rows.begin(); ty < rows.end(); ++ty) {
      const std::uint64_t y0 = ty * sh / th, y1 = std::max(y0 + 1, (ty + 1) * sh / th);
      auto* line = reinterpret_cast<std::uint32_t*>(out.scanLine(ty));
      for (std::uint64_t tx = 0; tx < tw; ++tx) {
        const std::uint64_t x0 = tx * sw / tw, x1 = std::max(x0 + 1, (tx + 1) * sw / tw);
        std::uint64_t r = 0, g = 0, b = 0;
        for (std::uint64_t y = y0; y < y1; ++y) {
          const std::uint32_t* from = m_pixels.data() + y * sw;
          for (std::uint64_t x = x0; x < x1; ++x) {
            r += (from[x] >> 16) & 0xFF, g += (from[x] >> 8) & 0xFF, b += from[x] & 0xFF;
          }
        }
        const std::uint64_t n = (y1 - y0) * (x1 - x0);
        line[tx] = 0xFF000000u | static_cast<std::uint32_t>(r / n) << 16 | static_cast<std::uint32_t>(g / n) << 8 |
                   static_cast<std::uint32_t>(b / n);
      }
    }
  });
  return out;
}

void PanoramaPicture::drawEveryPixel(const annotation::Annotation& annotation) {
  // Row by row, each picture row written in one pass (no division per pixel): 2 M pixels in a
  // few milliseconds, so that a segmentation's change is drawn this way, not point by point.
  const std::uint32_t rows = m_map->rows, cols = m_map->cols;
  const std::span<const std::uint32_t> groups = annotation.pointGroups();
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, rows, 8), [&](const auto& range) {
    for (std::uint32_t row = range.begin(); row < range.end(); ++row) {
      const std::uint32_t y = m_layout.flipRows ? rows - 1 - row : row;
      std::uint32_t* line = &m_pixels[std::size_t{y} * cols];
      for (std::uint32_t col = 0; col < cols; ++col) {
        line[m_layout.flipCols ? cols - 1 - col : col] = colourOf(row * cols + col, row, col, groups);
      }
    }
  });
}

void PanoramaPicture::redrawPoints(std::span<const std::uint32_t> points, const annotation::Annotation& annotation) {
  const core::PointCloud& cloud = m_dataset->cloud;
  if (points.size() >= m_pixels.size() / 4) {
    // A segmentation's millions: every pixel in order is faster than its points in any order.
    collectGroups(annotation);
    drawEveryPixel(annotation);
    return;
  }
  // Invalid pixels change with group edits that the point list does not carry; they are few:
  // those grouped before and those grouped now are drawn again.
  std::vector<std::uint32_t> before;
  for (const auto& [px, group] : m_invalidPixelGroup) before.push_back(px);
  collectGroups(annotation);
  if (cloud.hasScanGrid()) {
    // Each point has its own pixel, so a large change is drawn on every core.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1 << 14), [&](const auto& range) {
      for (std::size_t i = range.begin(); i < range.end(); ++i) {
        const std::uint32_t p = points[i];
        if (cloud.scanIndex[p] == m_mapIndex) drawPixel(cloud.row[p] * m_map->cols + cloud.col[p], annotation);
      }
    });
  }
  for (std::uint32_t px : before) drawPixel(px, annotation);
  for (const auto& [px, group] : m_invalidPixelGroup) drawPixel(px, annotation);
}

void PanoramaPicture::redrawChange(const annotation::ChangeNotice& notice, const annotation::Annotation& annotation) {
  bool looksChanged = false;
  if (notice.change) {
    for (const annotation::GroupEdit& e : notice.change->groups) {
      looksChanged |= e.before && e.after &&
                      (e.before->colour != e.after->colour || e.before->visible != e.after->visible ||
                       (m_colours.byLabel && e.before->label != e.after->label));
    }
  } else {
    looksChanged = !notice.groups.empty();  // a view-state notice carries no change: assume the worst
  }
  if (looksChanged) {
    collectGroups(annotation);
    drawEveryPixel(annotation);
  } else {
    redrawPoints(notice.points(), annotation);
  }
}

void PanoramaPicture::redrawSelection(const document::TemporarySelection& before,
                                      const document::TemporarySelection& after,
                                      const annotation::Annotation& annotation) {
  const core::PointCloud& cloud = m_dataset->cloud;
  auto forEachPixel = [&](const document::TemporarySelection& s, auto&& f) {
    if (cloud.hasScanGrid()) {
      for (std::uint32_t p : s.points) {
        if (cloud.scanIndex[p] == m_mapIndex) f(cloud.row[p] * m_map->cols + cloud.col[p]);
      }
    }
    for (const core::InvalidPixelRef& p : s.pixels) {
      if (p.map == m_mapIndex && p.pixel < m_selected.size()) f(p.pixel);
    }
  };
  forEachPixel(before, [&](std::uint32_t px) { m_selected[px] = false; });
  forEachPixel(after, [&](std::uint32_t px) { m_selected[px] = true; });
  forEachPixel(before, [&](std::uint32_t px) { drawPixel(px, annotation); });
  forEachPixel(after, [&](std::uint32_t px) { drawPixel(px, annotation); });
}

}  // namespace pcan::gui
