#include "gui/panorama/panorama_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "gui/app/session.h"

namespace pcan::gui {

PanoramaView::PanoramaView(Session& session, std::size_t map, std::unique_ptr<PanoramaPicture> picture,
                           QWidget* parent)
    : QWidget(parent), m_session(session), m_map(map), m_picture(std::move(picture)) {
  const document::Document& doc = *session.document();
  if (!m_picture || m_picture->groupColours().byLabel != session.groupColours().byLabel) {
    m_picture = std::make_unique<PanoramaPicture>(doc.dataset(), map);
    m_picture->setGroupColours(session.groupColours());
    m_picture->redrawAll(doc.annotation(), doc.selection());
  }
  setMinimumSize(200, 100);
  setFocusPolicy(Qt::StrongFocus);
  connect(&session, &Session::annotationChanged, this, &PanoramaView::annotationChanged);
  connect(&session, &Session::selectionChanged, this, &PanoramaView::selectionChanged);
  connect(&session, &Session::groupColoursChanged, this, [this] {
    m_picture->setGroupColours(m_session.groupColours());
    m_stale = true;
    if (isVisible()) showEvent(nullptr), update();
  });
}

QImage PanoramaView::image() const {
  return QImage(reinterpret_cast<const uchar*>(m_picture->pixels()), static_cast<int>(m_picture->width()),
                static_cast<int>(m_picture->height()), static_cast<qsizetype>(m_picture->width()) * 4,
                QImage::Format_RGB32);
}

void PanoramaView::annotationChanged(const annotation::ChangeNotice& notice) {
  if (!isVisible()) {
    m_stale = true;  // a tab not shown is drawn again when it is
    return;
  }
  m_picture->redrawChange(notice, m_session.document()->annotation());
  m_scaled = {};
  update();
}

void PanoramaView::selectionChanged() {
  if (!isVisible()) {
    m_stale = true;
    return;
  }
  const document::Document& doc = *m_session.document();
  m_picture->redrawSelection(m_session.previousSelection(), doc.selection(), doc.annotation());
  m_scaled = {};
  update();
}

void PanoramaView::showEvent(QShowEvent*) {
  if (!m_stale) return;
  m_stale = false;
  const document::Document& doc = *m_session.document();
  m_picture->redrawAll(doc.annotation(), doc.selection());
  m_scaled = {};
}

void PanoramaView::fit() {
  const double w = m_picture->width(), h = m_picture->height();
  m_scale = std::min(width() / w, height() / h);
  m_offset = QPointF((width() - w * m_scale) / 2, (height() - h * m_scale) / 2);
  m_fitted = true;
  update();
}

QPointF PanoramaView::widgetPositionOf(std::uint32_t mapPixel) const {
  const auto [x, y] = m_picture->pictureOf(mapPixel);
  return m_offset + QPointF((x + 0.5) * m_scale, (y + 0.5) * m_scale);
}

std::optional<std::uint32_t> PanoramaView::mapPixelAt(QPointF p) const {
  const QPointF q = (p - m_offset) / m_scale;
  if (q.x() < 0 || q.y() < 0 || q.x() >= m_picture->width() || q.y() >= m_picture->height()) return std::nullopt;
  return m_picture->mapPixelAt(static_cast<std::uint32_t>(q.x()), static_cast<std::uint32_t>(q.y()));
}

void PanoramaView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(38, 40, 46));
  const QSizeF size(m_picture->width() * m_scale, m_picture->height() * m_scale);
  if (m_scale < 1) {
    // Shrunk: smoothed once per zoom and per change of the picture, not at every paint (a pan or
    // a repaint of the window reuses it).
    const QSize target = size.toSize();
    if (m_scaled.size() != target) {
      m_scaled = QPixmap::fromImage(m_picture->shrunk(target.width(), target.height()));
    }
    painter.drawPixmap(m_offset, m_scaled);
  } else {
    painter.drawImage(QRectF(m_offset, size), image());  // nearest: each scan pixel a square
  }
}

void PanoramaView::resizeEvent(QResizeEvent*) {
  if (m_fitted) fit();
}

void PanoramaView::wheelEvent(QWheelEvent* e) {
  const double factor = std::pow(1.2, e->angleDelta().y() / 120.0);
  const double scale = std::clamp(m_scale * factor, 0.05, 64.0);
  const QPointF at = e->position();
  m_offset = at - (at - m_offset) * (scale / m_scale);  // the pixel under the cursor stays there
  m_scale = scale;
  m_fitted = false;
  update();
}

void PanoramaView::mousePressEvent(QMouseEvent* e) {
  m_lastMouse = e->position();
  // A selection tool takes the left button's click; with Ctrl held, or dragged, it pans.
  m_clickStart.reset();
  m_growSeed.reset();
  if (e->button() != Qt::LeftButton || m_session.tool() == SelectionTool::Camera || (e->modifiers() & Qt::ControlModifier)) {
    return;
  }
  if (isGrowing(m_session.tool())) {
    if (const std::optional<std::uint32_t> pixel = mapPixelAt(e->position())) {
      m_growSeed = e->position();
      emit growPressed(m_map, *pixel, e->modifiers());
    }
    return;
  }
  m_clickStart = e->position();
}

void PanoramaView::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton && m_growSeed) {
    m_growSeed.reset();
    emit growReleased(m_map);
    return;
  }
  if (e->button() != Qt::LeftButton || !m_clickStart) return;
  const bool moved = (e->position() - *m_clickStart).manhattanLength() >= 3;
  m_clickStart.reset();
  if (moved) return;
  if (const std::optional<std::uint32_t> pixel = mapPixelAt(e->position())) emit pixelClicked(m_map, *pixel, e->modifiers());
}

void PanoramaView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & (Qt::LeftButton | Qt::MiddleButton | Qt::RightButton))) return;
  if (m_growSeed && (e->buttons() & Qt::LeftButton)) {
    // The thesis's drag: the distance from the seed against the diagonal, both in map pixels.
    const QPointF d = (e->position() - *m_growSeed) / m_scale;
    emit growDragged(m_map, std::hypot(d.x(), d.y()), std::hypot(double(m_picture->width()), double(m_picture->height())));
    return;
  }
  m_offset += e->position() - m_lastMouse;
  m_lastMouse = e->position();
  m_fitted = false;
  update();
}

void PanoramaView::mouseDoubleClickEvent(QMouseEvent*) { fit(); }

}  // namespace pcan::gui
