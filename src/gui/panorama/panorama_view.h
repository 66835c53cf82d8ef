#pragma once
// PanoramaView: one panoramic map as a zoomable, pannable picture (thesis 5.6.2), upright, its
// groups and the temporary selection over it (panorama_picture.h). Wheel zooms about the cursor,
// a drag pans, a double click fits it to the tab. A tab not shown skips edits and is drawn again
// whole when it is shown (an edit of millions of points redraws the one picture in view).

#include <QImage>
#include <QPixmap>
#include <QWidget>
#include <memory>
#include <optional>

#include "gui/app/session.h"
#include "gui/panorama/panorama_picture.h"

namespace pcan::gui {

class PanoramaView : public QWidget {
  Q_OBJECT
 public:
  // `picture`: made on the worker that opened the document (null: made here).
  PanoramaView(Session& session, std::size_t map, std::unique_ptr<PanoramaPicture> picture = nullptr,
               QWidget* parent = nullptr);

  [[nodiscard]] std::size_t map() const { return m_map; }
  [[nodiscard]] const PanoramaPicture& picture() const { return *m_picture; }
  // Widget coordinates of a map pixel's centre, and the map pixel under a widget position (none
  // outside the picture).
  [[nodiscard]] QPointF widgetPositionOf(std::uint32_t mapPixel) const;
  [[nodiscard]] std::optional<std::uint32_t> mapPixelAt(QPointF widgetPosition) const;
  void fit();
  [[nodiscard]] double scale() const { return m_scale; }  // widget pixels per map pixel

 signals:
  // With a selection tool (the session's), a click on map pixel `mapPixel` (row * cols + col).
  void pixelClicked(std::size_t map, std::uint32_t mapPixel, Qt::KeyboardModifiers modifiers);
  // With a region growing tool: the left button went down on `mapPixel` (the seed), the mouse is
  // now `distance` map pixels from it (the map's diagonal is `diagonal`), the button came up.
  void growPressed(std::size_t map, std::uint32_t mapPixel, Qt::KeyboardModifiers modifiers);
  void growDragged(std::size_t map, double distance, double diagonal);
  void growReleased(std::size_t map);

 protected:
  void paintEvent(QPaintEvent*) override;
  void showEvent(QShowEvent*) override;
  void resizeEvent(QResizeEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;

 private:
  void annotationChanged(const annotation::ChangeNotice& notice);
  void selectionChanged();
  [[nodiscard]] QImage image() const;

  Session& m_session;
  std::size_t m_map;
  std::unique_ptr<PanoramaPicture> m_picture;
  double m_scale = 1;     // widget pixels per picture pixel
  QPointF m_offset;       // widget position of the picture's top-left corner
  bool m_fitted = true;   // follows the widget's size until the person zooms or pans
  bool m_stale = false;   // edits came while it was not shown
  QPixmap m_scaled;       // the picture shrunk to the present zoom, until it or the zoom changes
  QPointF m_lastMouse;
  std::optional<QPointF> m_clickStart;  // the left button went down with a selection tool here
  std::optional<QPointF> m_growSeed;    // ... with a region growing tool, on a pixel, here
};

}  // namespace pcan::gui
