#pragma once
// PointView: the 3D view (thesis 5.6.1; issue 14). Points are drawn from GPU buffers uploaded once
// per document, in draw order (draw_order.h): positions, the base colour of the chosen mode, and
// each point's group id and selection in one value (membership.h; a group's colour and visibility
// come from a small texture indexed by id, so recolouring a group rewrites the texture, not the
// points). The buffers are filled a chunk or two a frame from a PreparedCloud made on the worker
// that opened the document, so the window never waits for the whole upload; membership and
// selection changes upload only the slots of the points the document's notice names.
//
// Level of detail (draw_order.h): the buffers hold the octree's pages, each ranked so that its
// first ranks are an even subset of it, laid out in levels so that the first chunks uploaded are
// the whole cloud, thin. While the camera moves, a frame draws the first ranks of each page it
// sees, nearer pages denser, within its point budget (which follows the measured frame time
// toward frameTargetMs); pages out of view are not drawn. Once the camera has stopped, each frame
// adds the next budget's worth over the last frame (the window keeps its framebuffer), the
// nearest pages completed first, until every point in view is drawn.
//
// A QOpenGLWindow, shown in the main window through a window container (widget()), not a
// QOpenGLWidget: a QOpenGLWidget makes Qt compose the whole main window through OpenGL at every
// repaint of any widget (the status bar's progress, the groups panel), which with software OpenGL
// costs tens of milliseconds each; a window of its own swaps only itself.

#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLBuffer>
#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QOpenGLTexture>
#include <QOpenGLVertexArrayObject>
#include <QOpenGLWindow>
#include <QTimer>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "annotation/annotation.h"
#include "gui/app/session.h"
#include "gui/viewer3d/membership.h"
#include "gui/viewer3d/orbit_camera.h"
#include "gui/viewer3d/point_colouring.h"
#include "gui/viewer3d/prepared_cloud.h"
#include "selection/screen_index.h"

namespace pcan::gui {

struct DrawSettings {
  float pointSizePx = 2;          // 1 to 10 (thesis)
  std::size_t initialBudget = 150000;  // points in a moving frame, before the first measurement
  double frameTargetMs = 40;      // a moving frame's goal; the budget follows it
  int stillAfterMs = 150;         // the camera counts as stopped this long after the last move
};

class PointView : public QOpenGLWindow, protected QOpenGLFunctions_3_3_Core {
  Q_OBJECT
 public:
  // The view and the widget that shows it in `parent` (a window container).
  PointView(Session& session, QWidget* parent);
  ~PointView() override;

  [[nodiscard]] QWidget* widget() const { return m_widget; }

  [[nodiscard]] OrbitCamera& orbitCamera() { return m_camera; }
  [[nodiscard]] selection::Camera camera() const { return m_camera.camera(width(), height()); }
  [[nodiscard]] const DrawSettings& settings() const { return m_settings; }
  void setSettings(const DrawSettings& settings);
  // The document's buffers, prepared off the window's thread (after the session's
  // documentReplaced); without it the view prepares them itself at its first frame.
  void adopt(PreparedCloud prepared);
  // The order the view's buffers are in (null until a document's are prepared): a worker can put
  // values in it for expectGroups.
  [[nodiscard]] std::shared_ptr<const DrawOrder> drawOrder() const { return m_order; }
  // Each slot's group once the annotation's changeCount() is `atChangeCount` (prepared on a
  // worker for a planned step): that change's notice then copies them up instead of gathering.
  void expectGroups(core::Array<std::uint32_t> slotGroups, std::uint64_t atChangeCount);
  void setColourMode(ColourMode mode);  // drops values shown
  // Colours the points `ids` by their values on the ramp (0 blue to `high` red), every other point
  // dark grey, groups not laid over them, the legend named `name` (a fit's error: Show error);
  // clearValues() or another colour mode goes back.
  void showValues(std::span<const std::uint32_t> ids, std::span<const float> values, float high, QString name);
  void clearValues();
  [[nodiscard]] bool showingValues() const { return !m_valuesName.isEmpty(); }
  [[nodiscard]] ColourMode colourMode() const { return m_mode; }
  void setShowCloud(bool show);      // false: only the points of visible groups
  void setCutCeiling(bool cut);      // leave out the points above the overview's ceiling cut
  [[nodiscard]] bool cutCeiling() const { return m_cutCeiling; }
  void setStandardView(StandardView view);
  // Fly camera (thesis: Ctrl+C): a drag turns the view about the eye, W/A/S/D/Q/E move it.
  void setFlying(bool flying) { m_flying = flying; }
  [[nodiscard]] bool flying() const { return m_flying; }
  // "Transform 3D model": which global direction is up on screen.
  void setUpAxis(const Eigen::Vector3d& up);
  // As a drag of (dx, dy) pixels with the left button does (benchmarks drive the view so).
  void orbit(double dxPx, double dyPx);
  void fitView();
  void resetView();  // the first view again (selection::overviewCamera)

  // The next frame draws every point (screenshots and tests, which then grab it).
  void drawEverythingNextFrame();
  // Every point in view is drawn.
  [[nodiscard]] bool complete() const { return m_uploaded >= m_pointCount && m_allDrawn; }
  [[nodiscard]] double lastFrameMs() const { return m_lastFrameMs; }
  [[nodiscard]] std::size_t budget() const { return m_budget; }
  // The height above which points are not drawn (the cut ceiling), in the cloud's local frame as
  // its positions; +infinity when nothing is cut. The selection tools leave those points alone.
  [[nodiscard]] double cutAboveZ() const;
  // What this view draws, for the tools that must leave the rest alone: its point size, the cut
  // ceiling, and with the cloud hidden (groups only) every point outside a shown group marked.
  [[nodiscard]] selection::ViewOptions drawnOptions() const;
  // The frustum box to draw (its near face's four global corners, then its far face's, in the
  // same order), or none.
  void setFrustumBox(std::optional<std::array<Eigen::Vector3d, 8>> box);
  // The selection sphere to draw (global centre, radius in metres), or none.
  void setSphere(std::optional<std::pair<Eigen::Vector3d, double>> sphere);
  // The brush's radius in logical pixels, drawn as a circle about the mouse while it paints.
  void setBrushRadius(double px) { m_brushRadius = px; }
  [[nodiscard]] double brushRadius() const { return m_brushRadius; }

 signals:
  void cameraChanged();
  void cameraStopped();  // the camera has not moved for the refine delay (DrawSettings::stillAfterMs)
  void frameDrawn(double milliseconds, std::size_t points, bool complete);
  // With a selection tool (the session's), in logical pixels of camera(); the keys held at the
  // press say how to combine. A click (Point, or a Rectangle too small to be one):
  void pointClicked(QPoint at, Qt::KeyboardModifiers modifiers);
  // A shape being drawn, at every mouse move: the rectangle's two corners, the lasso's vertices
  // (free-hand: the path; by clicks: the corners so far), the brush's path. `finished` once, when
  // the button comes up (the lasso of clicks: at its double click).
  void shapeDrawn(pcan::gui::SelectionTool tool, const std::vector<QPointF>& shape, Qt::KeyboardModifiers modifiers,
                  bool finished);
  // The sphere tool with a sphere shown (thesis 5.5.2): Alt+Ctrl and a drag of (dx, dy) pixels
  // moves it in the view plane; Alt+D and the wheel along the view axis (notches, + away); Shift
  // and the wheel changes its radius (notches).
  void sphereDragged(double dxPx, double dyPx);
  void sphereWheeledAlongView(double notches);
  void sphereWheeledRadius(double notches);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;
  bool event(QEvent* e) override;

 private:
  void documentReplaced();
  void annotationChanged(const annotation::ChangeNotice& notice);
  void selectionChanged();
  void beginUpload();
  void uploadChunk();
  void uploadGroupTexture();
  // The three vertex buffers of kChunkPoints slots (prepared_cloud.h says why chunks).
  struct Chunk {
    Eigen::Vector3f origin, step;  // of its positions (chunk_positions.h)
    QOpenGLVertexArrayObject vao;
    QOpenGLBuffer positions{QOpenGLBuffer::VertexBuffer}, colours{QOpenGLBuffer::VertexBuffer},
        membership{QOpenGLBuffer::VertexBuffer};
  };
  enum class Attribute { Colours, Membership };
  // Slots [first, last] of an attribute into the chunks uploaded: the colours given (one per
  // point), or each point's group (the annotation's, or `slotGroups`, given in slot order) and
  // selection.
  void uploadSlots(Attribute attribute, std::uint32_t first, std::uint32_t last,
                   std::span<const core::Rgb8> colours = {}, const std::uint32_t* slotGroups = nullptr);
  // The slots of the given points: in runs, or every slot when there are many.
  void uploadPoints(Attribute attribute, std::span<const std::uint32_t> points, const std::uint32_t* slotGroups = nullptr);
  // The attribute's values of `count` slots from `first`, in m_scratch.
  const void* gatheredSlots(Attribute attribute, std::uint32_t first, std::uint32_t count,
                            std::span<const core::Rgb8> colours = {}, const std::uint32_t* slotGroups = nullptr);
  [[nodiscard]] std::size_t bytesOf(Attribute attribute) const {
    return attribute == Attribute::Colours ? sizeof(core::Rgb8) : m_membership.bytes();
  }
  // A group id past 15 bits: every uploaded slot's membership goes up again in 32 bits.
  void widenMembership();
  // Slot ranges (first, count), one draw each, a multi-draw per chunk.
  void drawRanges(std::vector<std::pair<std::uint32_t, std::uint32_t>>& ranges);
  // Draws this frame's share of the pages in view; returns the points drawn, and whether the
  // budget (not the points in view) limited them.
  std::pair<std::size_t, bool> drawPages(const Eigen::Matrix4f& localToClip, float maxZ, bool fresh);
  void releaseChunks();
  void restart();        // the picture changed: draw it again from its first points
  void cameraMoved();
  void touchedCamera();  // the person moved it: a resize keeps it
  struct OverlayPiece {
    QRect place;  // in the view, logical pixels
    QImage picture;
  };
  [[nodiscard]] std::vector<OverlayPiece> overlayPieces() const;
  void drawOverlay();
  void passOn(QKeyEvent* e);

  Session& m_session;
  QWidget* m_widget = nullptr;  // the container, owned by its parent
  OrbitCamera m_camera;
  DrawSettings m_settings;
  ColourMode m_mode = ColourMode::Own;
  RampRange m_ramp;
  QString m_valuesName;  // values shown instead of the colour mode (showValues), their legend's name
  // drawnOptions()'s mask, kept while the annotation and the groups' visibility stay as they were.
  mutable std::shared_ptr<const std::vector<bool>> m_hiddenMask;
  mutable std::pair<std::uint64_t, std::vector<std::uint32_t>> m_hiddenKey;
  bool m_showCloud = true, m_cutCeiling = true, m_flying = false, m_cameraTouched = false;
  std::optional<double> m_ceilingZ;  // global

  bool m_glReady = false, m_needUpload = false;
  QOpenGLShaderProgram m_program, m_overlayProgram;
  QOpenGLVertexArrayObject m_quad;  // the overlay's quad
  QOpenGLBuffer m_quadCorners{QOpenGLBuffer::VertexBuffer};
  std::vector<std::unique_ptr<Chunk>> m_chunks;  // the uploaded ones
  std::unique_ptr<QOpenGLTexture> m_groupTexture;
  std::optional<PreparedCloud> m_prepared;    // until it is all on the GPU
  std::shared_ptr<const DrawOrder> m_order;
  std::vector<bool> m_pointSelected;          // point order: the selection's points (a bit each)
  Membership m_membership;
  std::vector<char> m_scratch;                // gathered values on their way to the GPU
  std::vector<std::uint32_t> m_slotGroups;    // and what they are made of
  std::vector<std::uint8_t> m_slotSelected;
  struct ExpectedGroups {
    core::Array<std::uint32_t> slotGroups;
    std::uint64_t atChangeCount;
  };
  std::optional<ExpectedGroups> m_expectedGroups;
  std::uint32_t m_pointCount = 0, m_uploaded = 0;

  std::vector<std::uint32_t> m_pageDrawn;  // each page's first slots drawn since the last fresh frame
  std::size_t m_budget;
  std::array<double, 8> m_paces{};  // points a millisecond of drawing drew, in the last frames
  std::size_t m_paceCount = 0;
  bool m_moving = false, m_everything = false, m_fresh = true, m_allDrawn = false;
  double m_lastFrameMs = 0, m_swapMs = 0;
  QElapsedTimer m_paintEnded;  // since the last paintGL ended, to time the swap after it
  QTimer m_still;
  QTimer m_reframe;  // the first view framed again for a new shape
  QPoint m_lastMouse;
  std::optional<QPoint> m_gestureStart;  // the left button went down with a selection tool here
  // The shape being drawn (shapeDrawn), shown over the picture; the tool and keys it began with.
  std::vector<QPointF> m_shape;
  SelectionTool m_shapeTool = SelectionTool::Camera;
  Qt::KeyboardModifiers m_shapeKeys;
  bool m_dragged = false;     // the button moved 3 px or more since the press
  bool m_clickedPolygon = false;  // the lasso's corners come from clicks
  double m_brushRadius = 15;
  std::optional<std::pair<Eigen::Vector3d, double>> m_sphere;
  std::optional<std::array<Eigen::Vector3d, 8>> m_frustumBox;
  bool m_sphereMoving = false;  // an Alt+Ctrl drag moves it
  bool m_dHeld = false;         // D is down (Alt+D and the wheel)
};

}  // namespace pcan::gui
