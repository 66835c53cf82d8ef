#include "gui/viewer3d/point_view.h"

#include <Eigen/LU>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "core/labelling.h"
#include "gui/app/session.h"
#include "gui/viewer3d/draw_order.h"
#include "selection/overview_camera.h"

namespace pcan::gui {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
layout(location = 2) in uint group;
layout(location = 3) in uint selected;
uniform mat4 localToClip;
uniform sampler2D groupColours;  // rgb: the group's colour, a: 1 when it is shown
uniform int groupColumns;
uniform int groupCount;
uniform float pointSize;
uniform float maxZ;
uniform bool showCloud;
out vec3 vColour;
void main() {
  vec3 c = colour;
  bool inGroup = false;
  if (group != 0xFFFFFFFFu && int(group) < groupCount) {
    vec4 g = texelFetch(groupColours, ivec2(int(group) % groupColumns, int(group) / groupColumns), 0);
    if (g.a > 0.5) { c = g.rgb; inGroup = true; }
  }
  if (position.z > maxZ || (!inGroup && !showCloud)) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: not drawn
    return;
  }
  if (selected != 0u) c = mix(c, vec3(1.0, 0.85, 0.0), 0.75);
  vColour = c;
  gl_Position = localToClip * vec4(position, 1.0);
  gl_PointSize = pointSize;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

constexpr int kGroupColumns = 1024;
constexpr QColor kBackground(38, 40, 46);

}  // namespace

PointView::PointView(Session& session, QWidget* parent)
    : QOpenGLWidget(parent), m_session(session), m_budget(m_settings.initialBudget) {
  // The framebuffer is kept between frames: a still camera's frames add points to the last one.
  setUpdateBehavior(QOpenGLWidget::PartialUpdate);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(200, 150);
  m_still.setSingleShot(true);
  connect(&m_still, &QTimer::timeout, this, [this] {
    m_moving = false;
    update();
  });
  connect(&session, &Session::documentReplaced, this, &PointView::documentReplaced);
  connect(&session, &Session::annotationChanged, this, &PointView::annotationChanged);
  connect(&session, &Session::selectionChanged, this, &PointView::selectionChanged);
}

PointView::~PointView() {
  makeCurrent();
  m_groupTexture.reset();
  m_positions.destroy();
  m_colours.destroy();
  m_groups.destroy();
  m_selected.destroy();
  m_order.destroy();
  m_vao.destroy();
  doneCurrent();
}

void PointView::setSettings(const DrawSettings& settings) {
  m_settings = settings;
  m_settings.pointSizePx = std::clamp(m_settings.pointSizePx, 1.0f, 10.0f);
  restart();
}

void PointView::setColourMode(ColourMode mode) {
  m_mode = mode;
  if (!m_glReady || !m_session.document()) return;
  makeCurrent();
  uploadColours();
  doneCurrent();
  restart();
}

void PointView::setShowCloud(bool show) {
  m_showCloud = show;
  restart();
}

void PointView::setCutCeiling(bool cut) {
  m_cutCeiling = cut;
  restart();
}

void PointView::setStandardView(StandardView view) {
  m_camera.setStandardView(view);
  cameraMoved();
}

void PointView::fitView() {
  m_camera.fit();
  cameraMoved();
}

void PointView::resetView() {
  const document::Document* doc = m_session.document();
  if (!doc) return;
  const selection::Overview o = selection::overviewCamera(doc->dataset(), std::max(width(), 1), std::max(height(), 1));
  m_ceilingZ = o.maxZ;
  const Eigen::Matrix4d inverse = o.camera.view.inverse();
  const Eigen::Vector3d eye = inverse.block<3, 1>(0, 3);
  const Eigen::Vector3d forward = -inverse.block<3, 1>(0, 2);
  // The overview looks at the cloud's middle; the orbit turns about the point it looks at there.
  const auto [lo, hi] = doc->dataset().cloud.localBounds();
  const Eigen::Vector3d origin = doc->dataset().cloud.origin;
  const Eigen::Vector3d centre = origin + 0.5 * (lo + hi).cast<double>();
  m_camera.setScene(centre, std::max(0.5 * (hi - lo).cast<double>().norm(), 1e-3));
  m_camera.lookAt(eye, eye + forward * forward.dot(centre - eye));
  cameraMoved();
}

void PointView::drawEverythingNextFrame() {
  m_everything = true;
  m_drawn = 0;
  update();
}

void PointView::documentReplaced() {
  m_pointCount = 0;
  m_selectedFlags.clear();
  m_needUpload = true;
  m_mode = ColourMode::Own;
  if (const document::Document* doc = m_session.document(); doc && !available(m_mode, doc->dataset().cloud)) {
    m_mode = ColourMode::Height;
  }
  resetView();
  update();
}

void PointView::annotationChanged(const annotation::ChangeNotice& notice) {
  if (!m_glReady || m_needUpload) return;
  makeCurrent();
  if (!notice.groups.empty() || notice.viewOnly) uploadGroupTexture();
  if (notice.membership) {
    const auto points = notice.points();
    if (!points.empty()) {
      const auto [lo, hi] = std::minmax_element(points.begin(), points.end());
      uploadGroupRange(*lo, *hi);
    }
  }
  doneCurrent();
  restart();
}

void PointView::selectionChanged() {
  const document::Document* doc = m_session.document();
  if (!m_glReady || m_needUpload || !doc) return;
  std::uint32_t lo = UINT32_MAX, hi = 0;
  auto mark = [&](const std::vector<std::uint32_t>& points, std::uint8_t flag) {
    for (std::uint32_t p : points) {
      m_selectedFlags[p] = flag;
      lo = std::min(lo, p), hi = std::max(hi, p);
    }
  };
  mark(m_session.previousSelection().points, 0);
  mark(doc->selection().points, 1);
  if (lo > hi) return;
  makeCurrent();
  uploadSelectionRange(lo, hi);
  doneCurrent();
  restart();
}

void PointView::initializeGL() {
  initializeOpenGLFunctions();
  m_program.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader);
  m_program.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  m_program.link();
  m_vao.create();
  m_glReady = m_program.isLinked();
  m_needUpload = true;
}

void PointView::uploadAll() {
  m_needUpload = false;
  const document::Document* doc = m_session.document();
  m_pointCount = doc ? static_cast<std::uint32_t>(doc->dataset().cloud.pointCount()) : 0;
  if (!doc) return;
  const core::PointCloud& cloud = doc->dataset().cloud;
  uploadColours();  // binds and releases the vertex array itself
  m_vao.bind();
  auto make = [](QOpenGLBuffer& b, const void* bytesFrom, std::size_t bytes) {
    if (!b.isCreated()) b.create();
    b.bind();
    b.setUsagePattern(QOpenGLBuffer::StaticDraw);
    b.allocate(bytesFrom, static_cast<int>(bytes));
  };
  make(m_positions, cloud.positions.data(), cloud.pointCount() * sizeof(core::Vec3f));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  const auto groups = doc->annotation().pointGroups();
  make(m_groups, groups.data(), groups.size() * sizeof(std::uint32_t));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, 0, nullptr);
  m_selectedFlags.assign(m_pointCount, 0);
  for (std::uint32_t p : doc->selection().points) m_selectedFlags[p] = 1;
  make(m_selected, m_selectedFlags.data(), m_selectedFlags.size());
  glEnableVertexAttribArray(3);
  glVertexAttribIPointer(3, 1, GL_UNSIGNED_BYTE, 0, nullptr);
  const std::vector<std::uint32_t> order = levelOfDetailOrder(m_pointCount);
  make(m_order, order.data(), order.size() * sizeof(std::uint32_t));
  m_vao.release();
  uploadGroupTexture();
}

void PointView::uploadColours() {
  const document::Document* doc = m_session.document();
  if (!doc) return;
  const std::vector<core::Rgb8> colours = pointColours(doc->dataset().cloud, m_mode, &m_ramp);
  m_vao.bind();
  if (!m_colours.isCreated()) m_colours.create();
  m_colours.bind();
  m_colours.allocate(colours.data(), static_cast<int>(colours.size() * sizeof(core::Rgb8)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
  m_vao.release();
}

void PointView::uploadGroupTexture() {
  const document::Document* doc = m_session.document();
  if (!doc) return;
  const std::uint32_t count = std::max<std::uint32_t>(doc->annotation().nextGroupId(), 1);
  const int rows = static_cast<int>((count + kGroupColumns - 1) / kGroupColumns);
  std::vector<std::uint8_t> texels(std::size_t{kGroupColumns} * rows * 4, 0);
  for (const auto& [id, g] : doc->annotation().groups()) {
    if (id >= count) continue;
    std::uint8_t* t = &texels[std::size_t{id} * 4];
    t[0] = g.attributes.colour.r, t[1] = g.attributes.colour.g, t[2] = g.attributes.colour.b;
    t[3] = g.attributes.visible ? 255 : 0;
  }
  if (!m_groupTexture || m_groupTexture->height() != rows) {
    m_groupTexture = std::make_unique<QOpenGLTexture>(QOpenGLTexture::Target2D);
    m_groupTexture->setSize(kGroupColumns, rows);
    m_groupTexture->setFormat(QOpenGLTexture::RGBA8_UNorm);
    m_groupTexture->setMipLevels(1);
    m_groupTexture->setMinMagFilters(QOpenGLTexture::Nearest, QOpenGLTexture::Nearest);
    m_groupTexture->allocateStorage();
  }
  m_groupTexture->setData(QOpenGLTexture::RGBA, QOpenGLTexture::UInt8, texels.data());
}

void PointView::uploadGroupRange(std::uint32_t first, std::uint32_t last) {
  const auto groups = m_session.document()->annotation().pointGroups();
  m_groups.bind();
  m_groups.write(static_cast<int>(first * sizeof(std::uint32_t)), groups.data() + first,
                 static_cast<int>((last - first + 1) * sizeof(std::uint32_t)));
}

void PointView::uploadSelectionRange(std::uint32_t first, std::uint32_t last) {
  m_selected.bind();
  m_selected.write(static_cast<int>(first), m_selectedFlags.data() + first, static_cast<int>(last - first + 1));
}

void PointView::resizeGL(int, int) { restart(); }

void PointView::restart() {
  m_drawn = 0;
  update();
}

void PointView::cameraMoved() {
  m_moving = true;
  m_still.start(m_settings.stillAfterMs);
  emit cameraChanged();
  restart();
}

void PointView::paintGL() {
  QElapsedTimer clock;
  clock.start();
  if (m_needUpload && m_glReady) uploadAll();
  const bool fresh = m_drawn == 0;
  if (fresh) {
    glClearColor(kBackground.redF(), kBackground.greenF(), kBackground.blueF(), 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  std::size_t count = 0;
  if (m_glReady && m_pointCount > 0 && m_drawn < m_pointCount) {
    const document::Document* doc = m_session.document();
    const core::PointCloud& cloud = doc->dataset().cloud;
    // A moving camera's frame draws one budget from the start; a still one adds the next budget.
    const std::size_t first = m_moving ? 0 : m_drawn;
    count = m_everything ? m_pointCount - first : std::min<std::size_t>(m_budget, m_pointCount - first);
    const selection::Camera c = camera();
    Eigen::Matrix4d toOrigin = Eigen::Matrix4d::Identity();
    toOrigin.block<3, 1>(0, 3) = cloud.origin;
    const Eigen::Matrix4f localToClip = (c.projection * c.view * toOrigin).cast<float>();
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_PROGRAM_POINT_SIZE);
    m_program.bind();
    m_program.setUniformValue("localToClip", QMatrix4x4(localToClip.data()).transposed());
    m_program.setUniformValue("groupColumns", kGroupColumns);
    m_program.setUniformValue("groupCount", static_cast<int>(doc->annotation().nextGroupId()));
    m_program.setUniformValue("pointSize", m_settings.pointSizePx * static_cast<float>(devicePixelRatioF()));
    const bool cut = m_cutCeiling && m_ceilingZ;
    m_program.setUniformValue("maxZ", cut ? static_cast<float>(*m_ceilingZ - cloud.origin.z()) : 1e30f);
    m_program.setUniformValue("showCloud", m_showCloud);
    m_program.setUniformValue("groupColours", 0);
    glActiveTexture(GL_TEXTURE0);
    if (m_groupTexture) m_groupTexture->bind();
    m_vao.bind();
    m_order.bind();
    glDrawElements(GL_POINTS, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(first * sizeof(std::uint32_t)));
    m_vao.release();
    m_program.release();
    glDisable(GL_DEPTH_TEST);
    m_drawn = first + count;
    glFinish();  // the frame's real cost (software OpenGL draws here), for the budget
  }
  drawOverlay();
  m_lastFrameMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
  if (count > 0 && !m_everything) {
    // Follow the frame target: a frame that took twice as long draws half as many next time.
    const double scale = std::clamp(m_settings.frameTargetMs / std::max(m_lastFrameMs, 1.0), 0.5, 2.0);
    m_budget = std::clamp<std::size_t>(static_cast<std::size_t>(static_cast<double>(m_budget) * scale), 20000,
                                       50000000);
  }
  m_everything = false;
  emit frameDrawn(m_lastFrameMs, count, complete());
  if (!m_moving && !complete()) QTimer::singleShot(0, this, [this] { update(); });
}

void PointView::drawOverlay() {
  // The axis gizmo, bottom left: the global axes as the camera sees them.
  QPainter painter(this);
  painter.setRenderHint(QPainter::Antialiasing);
  const selection::Camera c = m_camera.camera(width(), height());
  const QPointF centre(42, height() - 42);
  const QColor colours[3] = {QColor(230, 70, 70), QColor(90, 200, 90), QColor(90, 140, 240)};
  const char* names[3] = {"x", "y", "z"};
  painter.fillRect(QRectF(centre.x() - 38, centre.y() - 38, 76, 76), kBackground);
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d a = c.view.block<3, 3>(0, 0) * Eigen::Vector3d::Unit(axis);
    const QPointF tip = centre + QPointF(a.x(), -a.y()) * 28;
    painter.setPen(QPen(colours[axis], 2));
    painter.drawLine(centre, tip);
    painter.drawText(tip + QPointF(a.x() * 6 - 3, -a.y() * 6 + 4), names[axis]);
  }
  if (m_mode == ColourMode::Height || m_mode == ColourMode::Curvature || m_mode == ColourMode::Intensity) {
    // The ramp's legend, bottom right.
    const QRectF bar(width() - 190, height() - 30, 160, 10);
    painter.fillRect(bar.adjusted(-8, -22, 8, 12), kBackground);
    for (int i = 0; i < 160; ++i) {
      const core::Rgb8 rgb = m_mode == ColourMode::Intensity
                                 ? core::Rgb8{static_cast<std::uint8_t>(i * 255 / 159), static_cast<std::uint8_t>(i * 255 / 159),
                                              static_cast<std::uint8_t>(i * 255 / 159)}
                                 : rampColour(static_cast<float>(i) / 159);
      painter.fillRect(QRectF(bar.x() + i, bar.y(), 1, bar.height()), QColor(rgb.r, rgb.g, rgb.b));
    }
    painter.setPen(Qt::white);
    painter.drawText(QPointF(bar.x(), bar.y() - 5), QString::number(m_ramp.low, 'g', 3));
    painter.drawText(QRectF(bar.x(), bar.y() - 19, bar.width(), 16), Qt::AlignRight | Qt::AlignVCenter,
                     QString::number(m_ramp.high, 'g', 3));
    painter.drawText(QRectF(bar.x(), bar.y() - 19, bar.width(), 16), Qt::AlignHCenter | Qt::AlignVCenter,
                     QString::fromStdString(nameOf(m_mode)));
  }
}

void PointView::mousePressEvent(QMouseEvent* e) {
  m_lastMouse = e->position().toPoint();
  m_dragButtons = e->buttons();
}

void PointView::mouseMoveEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint();
  const QPoint d = p - m_lastMouse;
  m_lastMouse = p;
  if (e->buttons() & Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier)) {
    m_camera.orbit(d.x(), d.y());
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton | Qt::LeftButton)) {
    m_camera.pan(d.x(), d.y(), height());
  } else {
    return;
  }
  cameraMoved();
}

void PointView::mouseReleaseEvent(QMouseEvent*) { m_dragButtons = {}; }

void PointView::wheelEvent(QWheelEvent* e) {
  m_camera.zoom(e->angleDelta().y() / 120.0);
  cameraMoved();
}

}  // namespace pcan::gui
