#pragma once
// PanoramaPicture: what one panoramic map's tab shows, as 32-bit pixels (0xAARRGGBB, Qt's RGB32)
// kept up to date pixel by pixel (no Qt here): the scan's colour (its intensity as grey when it
// has none), invalid pixels as a dark checkerboard, each visible group's colour blended over its
// pixels (thesis figure 5.7), the temporary selection in yellow over that.
//
// Upright: the rows are stored in scan order, whichever way the scanner wrote them; uprightLayout
// reads from the points which way is up (rows whose points lie higher above the scanner, along
// its up axis, go to the top) and which way is right (as a person at the scanner sees it, so the
// picture is not mirrored: azimuth falls to the right, looking down from above).

#include <QImage>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "annotation/annotation.h"
#include "core/dataset.h"
#include "document/temporary_selection.h"
#include "gui/app/group_colours.h"

namespace pcan::gui {

struct PanoramaLayout {
  bool flipRows = false;  // picture row y shows map row rows - 1 - y
  bool flipCols = false;  // picture column x shows map column cols - 1 - x
};
[[nodiscard]] PanoramaLayout uprightLayout(const core::Dataset& dataset, std::size_t map);

class PanoramaPicture {
 public:
  PanoramaPicture(const core::Dataset& dataset, std::size_t map);

  // The picture shrunk to targetWidth x targetHeight (each no larger than the picture's), smoothed.
  [[nodiscard]] QImage shrunk(int targetWidth, int targetHeight) const;
  [[nodiscard]] std::uint32_t width() const { return m_map->cols; }
  [[nodiscard]] std::uint32_t height() const { return m_map->rows; }
  [[nodiscard]] const PanoramaLayout& layout() const { return m_layout; }
  // Row-major in the picture's own (upright) order, width() per row.
  [[nodiscard]] const std::uint32_t* pixels() const { return m_pixels.data(); }
  // The map pixel (row * cols + col) shown at picture (x, y), and back.
  [[nodiscard]] std::uint32_t mapPixelAt(std::uint32_t x, std::uint32_t y) const;
  [[nodiscard]] std::pair<std::uint32_t, std::uint32_t> pictureOf(std::uint32_t mapPixel) const;

  // How groups are coloured (by group or by label); redrawAll shows it.
  void setGroupColours(const GroupColours& colours) { m_colours = colours; }
  [[nodiscard]] const GroupColours& groupColours() const { return m_colours; }
  // Everything again: groups, their colours and visibility, the selection.
  void redrawAll(const annotation::Annotation& annotation, const document::TemporarySelection& selection);
  // After an edit, undo or redo: the pixels of the points it moved and the groups' invalid pixels,
  // or every pixel when a group's colour or visibility changed.
  void redrawChange(const annotation::ChangeNotice& notice, const annotation::Annotation& annotation);
  // The selection moved from `before` to `after`: only the pixels of either are drawn again.
  void redrawSelection(const document::TemporarySelection& before, const document::TemporarySelection& after,
                       const annotation::Annotation& annotation);

 private:
  // The colour of a map pixel at (row, col) as the groups and selection have it (after collectGroups).
  [[nodiscard]] std::uint32_t colourOf(std::uint32_t mapPixel, std::uint32_t row, std::uint32_t col,
                                       std::span<const std::uint32_t> pointGroups) const;
  void drawPixel(std::uint32_t mapPixel, const annotation::Annotation& annotation);  // after collectGroups
  void collectGroups(const annotation::Annotation& annotation);
  void drawEveryPixel(const annotation::Annotation& annotation);  // after collectGroups, on every core
  void redrawPoints(std::span<const std::uint32_t> points, const annotation::Annotation& annotation);

  const core::Dataset* m_dataset;
  const core::PanoramicMap* m_map;
  std::uint16_t m_mapIndex;
  PanoramaLayout m_layout;
  float m_intensityScale = 1;
  std::vector<std::uint32_t> m_pixels;
  std::vector<bool> m_selected;                   // per map pixel, a bit (2 MB, not 17, for 16.8 M pixels)
  // The group of each invalid pixel a group holds (few: a map's worth would be 4 bytes a pixel).
  std::unordered_map<std::uint32_t, std::uint32_t> m_invalidPixelGroup;
  std::vector<std::uint32_t> m_groupColour;        // per group id: 0xFFRRGGBB when shown, 0 when not
  GroupColours m_colours;
};

}  // namespace pcan::gui
