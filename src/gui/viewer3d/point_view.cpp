#include "gui/viewer3d/point_view.h"

#include <Eigen/LU>
#include <QCoreApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWidget>
#include <QVector3D>
#include <QWheelEvent>
#include <algorithm>
#include <limits>
#include <cmath>
#include <type_traits>

#include "core/labelling.h"
#include "gui/app/session.h"
#include "selection/overview_camera.h"

namespace pcan::gui {

namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;  // a chunk's 16-bit counts, or floats (chunk_positions.h)
layout(location = 1) in vec3 colour;
layout(location = 2) in uint membership;  // group and selection (membership.h)
uniform mat4 localToClip;
uniform vec3 positionOrigin;  // the chunk's
uniform vec3 positionStep;
uniform sampler2D groupColours;  // rgb: the group's colour, a: 1 when it is shown
uniform int groupColumns;
uniform int groupCount;
uniform uint selectedBit;
uniform float pointSize;
uniform float maxZ;
uniform bool showCloud;
uniform bool showGroups;  // false while values are shown (a fit's error)
out vec3 vColour;
void main() {
  vec3 local = positionOrigin + positionStep * position;
  vec3 c = colour;
  bool inGroup = false;
  bool selected = membership >= selectedBit;
  uint group = selected ? membership - selectedBit : membership;  // "no group" is past groupCount
  if (showGroups && group < uint(groupCount)) {
    vec4 g = texelFetch(groupColours, ivec2(int(group) % groupColumns, int(group) / groupColumns), 0);
    if (g.a > 0.5) { c = g.rgb; inGroup = true; }
  }
  if (local.z > maxZ || (!inGroup && !showCloud)) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: not drawn
    return;
  }
  if (selected) c = mix(c, vec3(1.0, 0.85, 0.0), 0.75);
  vColour = c;
  gl_Position = localToClip * vec4(local, 1.0);
  gl_PointSize = pointSize;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 vColour;
out vec4 fragColour;
void main() { fragColour = vec4(vColour, 1.0); }
)";

// The overlay's pieces (the axis gizmo, the legend): an image each, on a quad.
constexpr const char* kOverlayVertexShader = R"(#version 330 core
layout(location = 0) in vec2 corner;  // (0, 0) bottom left to (1, 1) top right
uniform vec4 place;                   // left, bottom, right, top in clip coordinates
out vec2 uv;
void main() {
  uv = vec2(corner.x, 1.0 - corner.y);  // the image's first row is its top
  gl_Position = vec4(mix(place.xy, place.zw, corner), 0.0, 1.0);
}
)";

constexpr const char* kOverlayFragmentShader = R"(#version 330 core
in vec2 uv;
uniform sampler2D picture;
out vec4 fragColour;
void main() { fragColour = texture(picture, uv); }
)";

constexpr int kGroupColumns = 1024;
constexpr QColor kBackground(38, 40, 46);

}  // namespace

PointView::PointView(Session& session, QWidget* parent)
    // The framebuffer is kept between frames: a still camera's frames add points to the last one.
    : QOpenGLWindow(QOpenGLWindow::PartialUpdateBlit), m_session(session), m_budget(m_settings.initialBudget) {
  m_widget = QWidget::createWindowContainer(this, parent);
  m_widget->setFocusPolicy(Qt::StrongFocus);
  m_widget->setMinimumSize(200, 150);
  m_reframe.setSingleShot(true);
  m_reframe.setInterval(100);
  connect(&m_reframe, &QTimer::timeout, this, [this] {
    if (!m_cameraTouched) resetView();
  });
  // The swap's share of a frame (software OpenGL copies the picture to the display): the
  // budget leaves it its time.
  connect(this, &QOpenGLWindow::frameSwapped, this, [this] {
    if (m_paintEnded.isValid()) m_swapMs = 0.8 * m_swapMs + 0.2 * static_cast<double>(m_paintEnded.nsecsElapsed()) / 1e6;
  });
  m_still.setSingleShot(true);
  connect(&m_still, &QTimer::timeout, this, [this] {
    m_moving = false;
    update();
    emit cameraStopped();
  });
  connect(&session, &Session::documentReplaced, this, &PointView::documentReplaced);
  connect(&session, &Session::annotationChanged, this, &PointView::annotationChanged);
  connect(&session, &Session::selectionChanged, this, &PointView::selectionChanged);
  connect(&session, &Session::toolChanged, this, [this] {
    // A polygon left half clicked is dropped with its tool.
    m_shape.clear();
    m_clickedPolygon = false;
    m_gestureStart.reset();
    restart();
  });
  connect(&session, &Session::groupColoursChanged, this, [this] {
    if (!m_glReady || !m_session.document()) return;
    makeCurrent();
    uploadGroupTexture();
    doneCurrent();
    restart();
  });
}

PointView::~PointView() {
  makeCurrent();
  m_groupTexture.reset();
  releaseChunks();
  m_quadCorners.destroy();
  m_quad.destroy();
  doneCurrent();
}

void PointView::setSettings(const DrawSettings& settings) {
  m_settings = settings;
  m_settings.pointSizePx = std::clamp(m_settings.pointSizePx, 1.0f, 10.0f);
  m_budget = m_settings.initialBudget;
  m_paceCount = 0;
  restart();
}

void PointView::adopt(PreparedCloud prepared) {
  const document::Document* doc = m_session.document();
  m_mode = prepared.mode;
  m_ramp = prepared.ramp;
  m_order = prepared.order;
  // The flags follow every selection from now on, uploaded or not.
  m_pointSelected.assign(m_order->size(), false);
  if (doc) {
    for (std::uint32_t p : doc->selection().points) m_pointSelected[p] = true;
  }
  m_prepared = std::move(prepared);
  m_needUpload = true;
  restart();
}

void PointView::setColourMode(ColourMode mode) {
  const document::Document* doc = m_session.document();
  m_mode = mode;
  m_valuesName.clear();
  if (!doc) return;
  if (!m_order) return;  // not prepared yet: it will be in this mode
  const std::vector<core::Rgb8> colours = pointColours(doc->dataset().cloud, mode, &m_ramp);
  if (m_glReady && m_uploaded > 0) {
    makeCurrent();
    uploadSlots(Attribute::Colours, 0, m_uploaded - 1, colours);
    doneCurrent();
  }
  if (m_prepared) m_prepared->colours = m_order->permuted(std::span<const core::Rgb8>(colours));  // for the slots not uploaded yet
  restart();
}

void PointView::showValues(std::span<const std::uint32_t> ids, std::span<const float> values, float high, QString name) {
  const document::Document* doc = m_session.document();
  if (!doc || !m_order || ids.size() != values.size()) return;
  std::vector<core::Rgb8> colours(doc->dataset().cloud.pointCount(), core::Rgb8{70, 72, 78});
  const float scale = high > 0 ? 1 / high : 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (ids[k] < colours.size()) colours[ids[k]] = rampColour(std::min(1.0f, values[k] * scale));
  }
  m_valuesName = std::move(name);
  m_ramp = {0, high};
  if (m_glReady && m_uploaded > 0) {
    makeCurrent();
    uploadSlots(Attribute::Colours, 0, m_uploaded - 1, colours);
    doneCurrent();
  }
  if (m_prepared) m_prepared->colours = m_order->permuted(std::span<const core::Rgb8>(colours));
  restart();
}

void PointView::clearValues() {
  if (m_valuesName.isEmpty()) return;
  m_valuesName.clear();
  setColourMode(m_mode);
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
  touchedCamera();
  m_camera.setStandardView(view);
  cameraMoved();
}

void PointView::orbit(double dxPx, double dyPx) {
  m_camera.orbit(dxPx, dyPx);
  cameraMoved();
}

void PointView::touchedCamera() { m_cameraTouched = true; }

void PointView::setUpAxis(const Eigen::Vector3d& up) {
  touchedCamera();
  m_camera.setUpAxis(up);
  m_camera.fit();
  cameraMoved();
}

void PointView::fitView() {
  touchedCamera();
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
  const selection::Camera before = camera();
  m_camera.setScene(centre, std::max(0.5 * (hi - lo).cast<double>().norm(), 1e-3));
  m_camera.lookAt(eye, eye + forward * forward.dot(centre - eye));
  m_cameraTouched = false;
  // Framed again as it was (a resize that kept the shape): the picture stands.
  const selection::Camera after = camera();
  if (after.view.isApprox(before.view, 1e-12) && after.projection.isApprox(before.projection, 1e-12)) return;
  cameraMoved();
}

void PointView::drawEverythingNextFrame() {
  m_everything = true;
  restart();
}

void PointView::documentReplaced() {
  m_valuesName.clear();
  m_pointCount = m_uploaded = 0;
  m_prepared.reset();
  m_order.reset();
  m_expectedGroups.reset();
  m_pointSelected.clear();
  m_needUpload = true;
  if (const document::Document* doc = m_session.document()) m_mode = firstColourMode(doc->dataset().cloud);
  resetView();
  update();
}

void PointView::annotationChanged(const annotation::ChangeNotice& notice) {
  if (!m_order) return;  // not prepared yet: it will be from the annotation as it is then
  // Slots not on the GPU yet take the groups as they are when their chunk goes up.
  if (!m_glReady) return restart();
  makeCurrent();
  if (!notice.groups.empty() || notice.viewOnly) uploadGroupTexture();
  if (!m_membership.wide && !Membership::fitsNarrow(m_session.document()->annotation().nextGroupId())) {
    widenMembership();  // every slot again, as the annotation is now
  } else if (notice.membership) {
    // As prepared for this change (a segmentation's millions, gathered on a worker), if it was.
    const bool prepared = m_expectedGroups && m_expectedGroups->slotGroups.size() == m_pointCount &&
                          m_expectedGroups->atChangeCount == m_session.document()->annotation().changeCount();
    uploadPoints(Attribute::Membership, notice.points(), prepared ? m_expectedGroups->slotGroups.data() : nullptr);
  }
  m_expectedGroups.reset();  // for one change only
  doneCurrent();
  restart();
}

void PointView::expectGroups(core::Array<std::uint32_t> slotGroups, std::uint64_t atChangeCount) {
  m_expectedGroups = ExpectedGroups{std::move(slotGroups), atChangeCount};
}

void PointView::selectionChanged() {
  const document::Document* doc = m_session.document();
  if (!doc || !m_order) return;
  const std::vector<std::uint32_t>& before = m_session.previousSelection().points;
  const std::vector<std::uint32_t>& after = doc->selection().points;
  for (std::uint32_t p : before) m_pointSelected[p] = false;
  for (std::uint32_t p : after) m_pointSelected[p] = true;
  if (m_glReady && !(before.empty() && after.empty())) {
    std::vector<std::uint32_t> points(before);
    points.insert(points.end(), after.begin(), after.end());
    makeCurrent();
    uploadPoints(Attribute::Membership, points);
    doneCurrent();
  }
  restart();
}

void PointView::uploadPoints(Attribute attribute, std::span<const std::uint32_t> points, const std::uint32_t* slotGroups) {
  if (points.empty() || m_uploaded == 0) return;
  // Many (a segmentation's millions, a large selection): every uploaded slot, gathered page by
  // page on every core, costs less than finding and sorting their slots.
  if (points.size() >= (std::size_t{1} << 16) || points.size() > m_pointCount / 8) {
    uploadSlots(attribute, 0, m_uploaded - 1, {}, slotGroups);
    return;
  }
  // A page's order spreads neighbouring points over the whole page, so the slots of a small
  // change lie apart: runs, with short gaps bridged.
  constexpr std::uint32_t kBridged = 256;
  std::vector<std::uint32_t> touched;
  touched.reserve(points.size());
  for (std::uint32_t p : points) touched.push_back(m_order->slotOf(p));
  std::sort(touched.begin(), touched.end());
  for (std::size_t i = 0; i < touched.size();) {
    std::size_t j = i;
    while (j + 1 < touched.size() && touched[j + 1] - touched[j] <= kBridged) ++j;
    uploadSlots(attribute, touched[i], touched[j], {}, slotGroups);
    i = j + 1;
  }
}

void PointView::initializeGL() {
  initializeOpenGLFunctions();
  m_program.addShaderFromSourceCode(QOpenGLShader::Vertex, kVertexShader);
  m_program.addShaderFromSourceCode(QOpenGLShader::Fragment, kFragmentShader);
  m_program.link();
  m_glReady = m_program.isLinked();
  m_overlayProgram.addShaderFromSourceCode(QOpenGLShader::Vertex, kOverlayVertexShader);
  m_overlayProgram.addShaderFromSourceCode(QOpenGLShader::Fragment, kOverlayFragmentShader);
  m_overlayProgram.link();
  const float corners[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  m_quad.create();
  m_quad.bind();
  m_quadCorners.create();
  m_quadCorners.bind();
  m_quadCorners.allocate(corners, sizeof corners);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  m_quad.release();
  m_needUpload = true;
}

void PointView::beginUpload() {
  m_needUpload = false;
  const document::Document* doc = m_session.document();
  m_pointCount = doc ? static_cast<std::uint32_t>(doc->dataset().cloud.pointCount()) : 0;
  m_uploaded = 0;
  if (!doc) return;
  if (!m_prepared || m_prepared->order->size() != m_pointCount) {
    // Nobody prepared it (tests that build the view alone).
    adopt(prepareCloud(doc->dataset().cloud, m_session.document()->indexes().octree(), m_mode));
    m_needUpload = false;
  }
  releaseChunks();
  m_membership.wide = !Membership::fitsNarrow(doc->annotation().nextGroupId());
  uploadGroupTexture();
}

void PointView::releaseChunks() {
  for (auto& c : m_chunks) {
    c->positions.destroy(), c->colours.destroy(), c->membership.destroy();
    c->vao.destroy();
  }
  m_chunks.clear();
}

void PointView::uploadChunk() {
  const std::uint32_t first = m_uploaded;
  const std::uint32_t count = std::min(m_pointCount - first, kChunkPoints);
  auto& c = m_chunks.emplace_back(std::make_unique<Chunk>());
  c->vao.create();
  c->vao.bind();
  auto fill = [](QOpenGLBuffer& b, const void* values, std::size_t bytes) {
    b.create();
    b.bind();
    b.setUsagePattern(QOpenGLBuffer::StaticDraw);
    b.allocate(values, static_cast<int>(bytes));
  };
  ChunkPositions& positions = m_prepared->positions[first / kChunkPoints];
  fill(c->positions, positions.data(), positions.bytes());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, positions.quantised() ? GL_UNSIGNED_SHORT : GL_FLOAT, GL_FALSE, 0, nullptr);
  c->origin = positions.origin, c->step = positions.step;
  fill(c->colours, m_prepared->colours.data() + first, std::size_t{count} * sizeof(core::Rgb8));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
  // Groups and selection as they are now: edits made while the cloud goes up are in them.
  fill(c->membership, gatheredSlots(Attribute::Membership, first, count), std::size_t{count} * m_membership.bytes());
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 1, m_membership.wide ? GL_UNSIGNED_INT : GL_UNSIGNED_SHORT, 0, nullptr);
  c->vao.release();
  m_uploaded = first + count;
  // What is on the GPU leaves the CPU at once (the driver's copy and ours would otherwise both be
  // there until the last chunk: 0.4 GB at 48.5 M points).
  positions = {};
  core::releasePages(m_prepared->counts.data() + std::size_t{first} * 3, std::size_t{count} * 3 * sizeof(std::uint16_t));
  core::releasePages(m_prepared->colours.data() + first, std::size_t{count} * sizeof(core::Rgb8));
  if (m_uploaded == m_pointCount) m_prepared.reset();
}

const void* PointView::gatheredSlots(Attribute attribute, std::uint32_t first, std::uint32_t count,
                                     std::span<const core::Rgb8> colours, const std::uint32_t* slotGroups) {
  m_scratch.resize(std::size_t{count} * bytesOf(attribute));
  if (attribute == Attribute::Colours) {
    m_order->gather(colours, first, count, reinterpret_cast<core::Rgb8*>(m_scratch.data()));
    return m_scratch.data();
  }
  const std::uint32_t* groups = slotGroups ? slotGroups + first : nullptr;
  if (!groups) {
    m_slotGroups.resize(count);
    m_order->gather(m_session.document()->annotation().pointGroups(), first, count, m_slotGroups.data());
    groups = m_slotGroups.data();
  }
  m_slotSelected.resize(count);
  if (m_session.document()->selection().points.empty()) {
    // Nothing selected, the usual case: no flags to gather (for every slot, 22 ms of a plane
    // detection's commit at 5.8 M points).
    std::fill(m_slotSelected.begin(), m_slotSelected.end(), 0);
  } else {
    m_order->gather(m_pointSelected, first, count, m_slotSelected.data());
  }
  const auto encode = [&](auto* out) {
    for (std::uint32_t i = 0; i < count; ++i) {
      out[i] = static_cast<std::remove_pointer_t<decltype(out)>>(m_membership.encode(groups[i], m_slotSelected[i] != 0));
    }
  };
  if (m_membership.wide) {
    encode(reinterpret_cast<std::uint32_t*>(m_scratch.data()));
  } else {
    encode(reinterpret_cast<std::uint16_t*>(m_scratch.data()));
  }
  return m_scratch.data();
}

void PointView::widenMembership() {
  m_membership.wide = true;
  for (std::size_t k = 0; k < m_chunks.size(); ++k) {
    Chunk& c = *m_chunks[k];
    const auto first = static_cast<std::uint32_t>(k * kChunkPoints);
    const std::uint32_t count = std::min(m_uploaded - first, kChunkPoints);
    c.vao.bind();
    c.membership.bind();
    c.membership.allocate(gatheredSlots(Attribute::Membership, first, count), static_cast<int>(std::size_t{count} * 4));
    glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, 0, nullptr);
    c.vao.release();
  }
}

void PointView::uploadSlots(Attribute attribute, std::uint32_t first, std::uint32_t last,
                            std::span<const core::Rgb8> colours, const std::uint32_t* slotGroups) {
  const std::size_t bytes = bytesOf(attribute);
  // Only the chunks on the GPU: the rest take their values when they go up.
  if (m_uploaded == 0) return;
  last = std::min(last, m_uploaded - 1);
  if (first > last) return;
  for (std::uint32_t k = first / kChunkPoints; k < m_chunks.size() && k * kChunkPoints <= last; ++k) {
    const std::uint32_t begin = std::max(first, k * kChunkPoints), end = std::min(last, (k + 1) * kChunkPoints - 1);
    Chunk& c = *m_chunks[k];
    QOpenGLBuffer& b = attribute == Attribute::Colours ? c.colours : c.membership;
    b.bind();
    const void* values = gatheredSlots(attribute, begin, end - begin + 1, colours, slotGroups);
    b.write(static_cast<int>((begin - k * kChunkPoints) * bytes), values,
            static_cast<int>((std::size_t{end} - begin + 1) * bytes));
  }
}

void PointView::drawRanges(std::vector<std::pair<std::uint32_t, std::uint32_t>>& ranges) {
  std::sort(ranges.begin(), ranges.end());
  std::vector<GLint> firsts;
  std::vector<GLsizei> counts;
  std::size_t chunk = 0;
  const auto flush = [&] {
    if (firsts.empty()) return;
    Chunk& c = *m_chunks[chunk];
    m_program.setUniformValue("positionOrigin", QVector3D(c.origin.x(), c.origin.y(), c.origin.z()));
    m_program.setUniformValue("positionStep", QVector3D(c.step.x(), c.step.y(), c.step.z()));
    c.vao.bind();
    glMultiDrawArrays(GL_POINTS, firsts.data(), counts.data(), static_cast<GLsizei>(firsts.size()));
    c.vao.release();
    firsts.clear(), counts.clear();
  };
  for (auto [first, count] : ranges) {
    // A range may cross into the next chunk: one draw in each.
    for (std::uint32_t end = first + count; first < end;) {
      const std::size_t k = first / kChunkPoints;
      if (k >= m_chunks.size()) break;
      if (k != chunk) flush(), chunk = k;
      const std::uint32_t stop = std::min<std::uint32_t>(end, static_cast<std::uint32_t>((k + 1) * kChunkPoints));
      firsts.push_back(static_cast<GLint>(first - k * kChunkPoints));
      counts.push_back(static_cast<GLsizei>(stop - first));
      first = stop;
    }
  }
  flush();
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
    const core::Rgb8 c = m_session.groupColours().colourOf(g.attributes);
    t[0] = c.r, t[1] = c.g, t[2] = c.b;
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

void PointView::resizeGL(int, int) {
  // The first view frames the cloud for the view's shape: it follows the shape until the person
  // moves the camera.
  // (once the resizing settles: the overview samples the cloud, tens of milliseconds at millions)
  if (!m_cameraTouched) m_reframe.start();
  restart();
}

void PointView::restart() {
  m_fresh = true;
  m_allDrawn = false;
  update();
}

void PointView::cameraMoved() {
  m_moving = true;
  m_still.start(m_settings.stillAfterMs);
  emit cameraChanged();
  restart();
}

std::pair<std::size_t, bool> PointView::drawPages(const Eigen::Matrix4f& localToClip, float maxZ, bool fresh) {
  const std::span<const DrawOrder::Page> pages = m_order->pages();
  if (fresh || m_pageDrawn.size() != pages.size()) m_pageDrawn.assign(pages.size(), 0);
  const auto onGpu = [this](const DrawOrder::Page& page) { return m_order->ranksBelow(page, m_uploaded); };
  std::vector<DrawOrder::Visible> visible = m_order->visiblePages(localToClip, maxZ);
  bool limited = false;
  if (m_everything) {
    for (DrawOrder::Visible& v : visible) v.share = pages[v.page].count;
  } else if (fresh) {
    limited = m_order->shareBudget(visible, m_budget);
  } else {
    // A still camera: the next budget's worth, the nearest pages completed first.
    std::size_t left = m_budget;
    for (DrawOrder::Visible& v : visible) {
      const std::uint32_t drawn = m_pageDrawn[v.page];
      // (only what is on the GPU: the budget is not spent on pages still to come)
      const auto more = static_cast<std::uint32_t>(std::min<std::size_t>(onGpu(pages[v.page]) - drawn, left));
      v.share = drawn + more;
      left -= more;
    }
    limited = left == 0;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges;
  std::size_t count = 0;
  bool everyPoint = true;
  for (const DrawOrder::Visible& v : visible) {
    const DrawOrder::Page& page = pages[v.page];
    // While the cloud goes up, a page is drawn as far as it is on the GPU.
    const std::uint32_t from = m_pageDrawn[v.page], to = std::max(from, std::min(v.share, onGpu(page)));
    m_order->forEachRange(page, from, to, [&](std::uint32_t slot, std::uint32_t n) { ranges.emplace_back(slot, n); });
    count += to - from;
    m_pageDrawn[v.page] = to;
    everyPoint = everyPoint && to == page.count;
  }
  drawRanges(ranges);
  m_allDrawn = everyPoint;
  return {count, limited};
}

void PointView::paintGL() {
  QElapsedTimer clock;
  clock.start();
  if (m_needUpload && m_glReady) beginUpload();
  // A chunk, and more while another as long as the last fits in half the frame's time; all of
  // them when the frame must show everything (a screenshot, a test).
  while (m_glReady && m_uploaded < m_pointCount) {
    const double before = static_cast<double>(clock.nsecsElapsed()) / 1e6;
    uploadChunk();
    const double after = static_cast<double>(clock.nsecsElapsed()) / 1e6;
    if (!m_everything && after + (after - before) > m_settings.frameTargetMs / 2) break;
  }
  // A moving camera's frame draws its shares afresh; a still one adds the next budget.
  const bool fresh = m_fresh || m_moving;
  if (fresh) {
    glClearColor(kBackground.redF(), kBackground.greenF(), kBackground.blueF(), 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  m_fresh = false;
  std::size_t count = 0;
  bool limited = false;
  double drawMs = 0;
  if (m_pointCount == 0) m_allDrawn = true;  // nothing to draw (no document yet): no more frames
  if (m_glReady && m_pointCount > 0 && m_uploaded > 0) {
    const document::Document* doc = m_session.document();
    const core::PointCloud& cloud = doc->dataset().cloud;
    const selection::Camera c = camera();
    Eigen::Matrix4d toOrigin = Eigen::Matrix4d::Identity();
    toOrigin.block<3, 1>(0, 3) = cloud.origin;
    const Eigen::Matrix4f localToClip = (c.projection * c.view * toOrigin).cast<float>();
    const float maxZ = static_cast<float>(std::min(cutAboveZ(), 1e30));
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_PROGRAM_POINT_SIZE);
    m_program.bind();
    m_program.setUniformValue("localToClip", QMatrix4x4(localToClip.data()).transposed());
    m_program.setUniformValue("groupColumns", kGroupColumns);
    m_program.setUniformValue("groupCount", static_cast<int>(doc->annotation().nextGroupId()));
    glUniform1ui(m_program.uniformLocation("selectedBit"), m_membership.selectedBit());
    m_program.setUniformValue("pointSize", m_settings.pointSizePx * static_cast<float>(devicePixelRatio()));
    m_program.setUniformValue("maxZ", maxZ);
    m_program.setUniformValue("showCloud", m_showCloud || !m_valuesName.isEmpty());
    m_program.setUniformValue("showGroups", m_valuesName.isEmpty());
    m_program.setUniformValue("groupColours", 0);
    glActiveTexture(GL_TEXTURE0);
    if (m_groupTexture) m_groupTexture->bind();
    const qint64 drawStart = clock.nsecsElapsed();
    std::tie(count, limited) = drawPages(localToClip, maxZ, fresh);
    m_program.release();
    glDisable(GL_DEPTH_TEST);
    glFinish();  // the frame's real cost (software OpenGL draws here), for the budget
    drawMs = static_cast<double>(clock.nsecsElapsed() - drawStart) / 1e6;
  }
  drawOverlay();
  m_lastFrameMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
  if (limited && !m_everything && count >= m_budget / 4) {
    // Follow the frame target from the points a millisecond of drawing drew, leaving the frame's
    // other work (a chunk's upload) its time. The pace is the slowest of the last frames': with
    // other work on the cores (a plane detection) it changes twofold from one frame to the next,
    // and a budget from the last frame alone made every quick frame's successor take 70 ms. It
    // grows slowly and shrinks fast for the same reason.
    const double otherMs = m_lastFrameMs - drawMs + m_swapMs;
    const double drawTarget = std::max(m_settings.frameTargetMs - otherMs, m_settings.frameTargetMs / 4);
    m_paces[m_paceCount++ % m_paces.size()] = static_cast<double>(count) / std::max(drawMs, 0.5);
    const double pace = *std::min_element(m_paces.begin(), m_paces.begin() + std::min(m_paceCount, m_paces.size()));
    const double proposed = pace * drawTarget;
    const double budget = static_cast<double>(m_budget);
    m_budget = std::clamp<std::size_t>(static_cast<std::size_t>(std::clamp(proposed, 0.5 * budget, 1.25 * budget)),
                                       20000, 50000000);
  }
  m_paintEnded.start();
  // Drawing everything waits for the upload: the frames that upload keep the request.
  if (m_uploaded >= m_pointCount) m_everything = false;
  emit frameDrawn(m_lastFrameMs, count, complete());
  if ((!m_moving || m_uploaded < m_pointCount) && !complete()) QTimer::singleShot(0, this, [this] { update(); });
}

std::vector<PointView::OverlayPiece> PointView::overlayPieces() const {
  // Painted on images by the raster engine: a QPainter on the GL window itself first sets up Qt's
  // OpenGL paint engine, which took 130 ms of the first frame with software OpenGL.
  std::vector<OverlayPiece> pieces;
  pieces.reserve(8);  // piece() hands out a reference into it
  const qreal ratio = devicePixelRatio();
  const auto piece = [&](QRect place) -> QImage& {
    QImage picture((place.size() * ratio), QImage::Format_ARGB32_Premultiplied);
    picture.setDevicePixelRatio(ratio);
    picture.fill(kBackground);
    pieces.push_back({place, std::move(picture)});
    return pieces.back().picture;
  };
  // A translucent piece over the points (the tools' shapes), `draw` painting it in view
  // coordinates; nothing when `bounds`, grown by `margin`, leaves the view.
  const auto drawOver = [&](QRectF bounds, double margin, auto&& draw) {
    const QRect place = bounds.adjusted(-margin, -margin, margin, margin).toAlignedRect().intersected(QRect(0, 0, width(), height()));
    if (place.isEmpty()) return;
    QImage& picture = piece(place);
    picture.fill(Qt::transparent);
    QPainter painter(&picture);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.translate(-place.topLeft());
    draw(painter);
  };
  const selection::Camera seen = m_camera.camera(width(), height());
  const auto toScreen = [&](const Eigen::Vector4d& clip) {
    return QPointF((clip.x() / clip.w() + 1) * 0.5 * width(), (1 - clip.y() / clip.w()) * 0.5 * height());
  };
  {
    // The axis gizmo, bottom left: the global axes as the camera sees them.
    QImage& picture = piece(QRect(4, height() - 80, 76, 76));
    QPainter painter(&picture);
    painter.setRenderHint(QPainter::Antialiasing);
    const selection::Camera c = m_camera.camera(width(), height());
    const QPointF centre(38, 38);
    const QColor colours[3] = {QColor(230, 70, 70), QColor(90, 200, 90), QColor(90, 140, 240)};
    const char* names[3] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d a = c.view.block<3, 3>(0, 0) * Eigen::Vector3d::Unit(axis);
      const QPointF tip = centre + QPointF(a.x(), -a.y()) * 28;
      painter.setPen(QPen(colours[axis], 2));
      painter.drawLine(centre, tip);
      painter.drawText(tip + QPointF(a.x() * 6 - 3, -a.y() * 6 + 4), names[axis]);
    }
  }
  if (!m_valuesName.isEmpty() || m_mode == ColourMode::Height || m_mode == ColourMode::Curvature ||
      m_mode == ColourMode::Intensity) {
    // The ramp's legend, bottom right.
    // The mode's name on top, the ends' values under it, then the ramp (a long value, such as
    // 6.41e-05, then meets no other text).
    QImage& picture = piece(QRect(width() - 198, height() - 66, 176, 58));
    QPainter painter(&picture);
    const QRectF bar(8, 40, 160, 10);
    for (int i = 0; i < 160; ++i) {
      const core::Rgb8 rgb = m_mode == ColourMode::Intensity
                                 ? core::Rgb8{static_cast<std::uint8_t>(i * 255 / 159), static_cast<std::uint8_t>(i * 255 / 159),
                                              static_cast<std::uint8_t>(i * 255 / 159)}
                                 : rampColour(static_cast<float>(i) / 159);
      painter.fillRect(QRectF(bar.x() + i, bar.y(), 1, bar.height()), QColor(rgb.r, rgb.g, rgb.b));
    }
    painter.setPen(Qt::white);
    painter.drawText(QRectF(bar.x(), 2, bar.width(), 16), Qt::AlignHCenter | Qt::AlignVCenter,
                     m_valuesName.isEmpty() ? QString::fromStdString(nameOf(m_mode)) : m_valuesName);
    painter.drawText(QRectF(bar.x(), 20, bar.width(), 16), Qt::AlignLeft | Qt::AlignVCenter, QString::number(m_ramp.low, 'g', 3));
    painter.drawText(QRectF(bar.x(), 20, bar.width(), 16), Qt::AlignRight | Qt::AlignVCenter, QString::number(m_ramp.high, 'g', 3));
  }
  if (m_frustumBox) {
    // The frustum's twelve edges as the camera sees them now (an edge behind the eye is left out).
    std::array<std::optional<QPointF>, 8> at;
    QRectF bounds;
    for (std::size_t k = 0; k < 8; ++k) {
      const Eigen::Vector4d clip = seen.projection * seen.view * (*m_frustumBox)[k].homogeneous();
      if (!(clip.w() > 1e-9)) continue;
      at[k] = toScreen(clip);
      bounds = bounds.isNull() ? QRectF(*at[k], QSizeF(1, 1)) : bounds.united(QRectF(*at[k], QSizeF(1, 1)));
    }
    drawOver(bounds, 3, [&](QPainter& painter) {
      painter.setPen(QPen(QColor(255, 217, 0), 1.5));
      const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
      for (const auto& [a, b] : edges) {
        if (at[a] && at[b]) painter.drawLine(*at[a], *at[b]);
      }
    });
  }
  if (m_sphere) {
    // The sphere as the camera sees it: its outline circle, filled translucent.
    const Eigen::Vector4d eye = seen.view * m_sphere->first.homogeneous();
    const Eigen::Vector4d centreClip = seen.projection * eye;
    const Eigen::Vector4d edgeClip = seen.projection * (eye + Eigen::Vector4d(m_sphere->second, 0, 0, 0));
    if (centreClip.w() > 0 && edgeClip.w() > 0) {
      const QPointF centre = toScreen(centreClip);
      const double r = std::hypot(toScreen(edgeClip).x() - centre.x(), toScreen(edgeClip).y() - centre.y());
      if (r < 4 * (width() + height())) {
        drawOver(QRectF(centre - QPointF(r, r), QSizeF(2 * r, 2 * r)), 3, [&](QPainter& painter) {
          painter.setPen(QPen(QColor(255, 217, 0), 1.5));
          painter.setBrush(QColor(255, 217, 0, 45));
          painter.drawEllipse(centre, r, r);
        });
      }
    }
  }
  if (m_shape.size() >= 1 && drawsShape(m_shapeTool)) {
    // The shape being drawn.
    QRectF bounds(m_shape.front(), QSizeF(0, 0));
    for (const QPointF& p : m_shape) bounds |= QRectF(p, QSizeF(0, 0));
    drawOver(bounds, (m_shapeTool == SelectionTool::Brush ? m_brushRadius : 0) + 3, [&](QPainter& painter) {
      const QColor yellow(255, 217, 0);
      painter.setPen(QPen(yellow, 2));
      switch (m_shapeTool) {
        case SelectionTool::Rectangle:
          if (m_shape.size() == 2) painter.drawRect(QRectF(m_shape[0], m_shape[1]).normalized());
          break;
        case SelectionTool::Lasso:
          painter.setBrush(QColor(255, 217, 0, 40));
          painter.drawPolygon(m_shape.data(), static_cast<int>(m_shape.size()));
          break;
        default:  // the brush: its stroke, and its circle at the mouse
          painter.setPen(QPen(QColor(255, 217, 0, 70), 2 * m_brushRadius, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
          painter.drawPolyline(m_shape.data(), static_cast<int>(m_shape.size()));
          painter.setPen(QPen(yellow, 1.5));
          painter.setBrush(Qt::NoBrush);
          painter.drawEllipse(m_shape.back(), m_brushRadius, m_brushRadius);
          break;
      }
    });
  }
  return pieces;
}

void PointView::drawOverlay() {
  if (!m_overlayProgram.isLinked()) return;
  m_overlayProgram.bind();
  m_overlayProgram.setUniformValue("picture", 0);
  // The opaque pieces cover, the shapes' translucent ones show the points through them (the
  // textures hold straight alpha: QOpenGLTexture converts the images to RGBA8888).
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glActiveTexture(GL_TEXTURE0);
  m_quad.bind();
  for (const OverlayPiece& p : overlayPieces()) {
    QOpenGLTexture texture(p.picture, QOpenGLTexture::DontGenerateMipMaps);
    texture.setMinMagFilters(QOpenGLTexture::Nearest, QOpenGLTexture::Nearest);
    texture.bind();
    // The piece's place in clip coordinates (y up).
    const QRectF r(p.place);
    const auto w = static_cast<float>(width()), h = static_cast<float>(height());
    const auto x = [w](qreal v) { return 2 * static_cast<float>(v) / w - 1; };
    const auto y = [h](qreal v) { return 1 - 2 * static_cast<float>(v) / h; };
    m_overlayProgram.setUniformValue("place", QVector4D(x(r.left()), y(r.bottom()), x(r.right()), y(r.top())));
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  m_quad.release();
  m_overlayProgram.release();
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
}

double PointView::cutAboveZ() const {
  const document::Document* doc = m_session.document();
  if (!doc || !m_cutCeiling || !m_ceilingZ) return std::numeric_limits<double>::infinity();
  return *m_ceilingZ - doc->dataset().cloud.origin.z();
}

selection::ViewOptions PointView::drawnOptions() const {
  selection::ViewOptions o;
  o.pointSizePx = m_settings.pointSizePx;
  o.cutAboveZ = cutAboveZ();
  const document::Document* doc = m_session.document();
  if (m_showCloud || !doc) return o;
  // As the shader draws: with the cloud hidden, only the points of shown groups.
  const annotation::Annotation& a = doc->annotation();
  std::pair<std::uint64_t, std::vector<std::uint32_t>> key{a.changeCount(), {}};
  for (const auto& [id, g] : a.groups()) {
    if (g.attributes.visible) key.second.push_back(id);
  }
  if (!m_hiddenMask || key != m_hiddenKey) {
    const std::span<const std::uint32_t> groupOf = a.pointGroups();
    auto mask = std::make_shared<std::vector<bool>>(groupOf.size(), true);
    for (std::size_t p = 0; p < groupOf.size(); ++p) {
      if (std::binary_search(key.second.begin(), key.second.end(), groupOf[p])) (*mask)[p] = false;
    }
    m_hiddenMask = std::move(mask);
    m_hiddenKey = std::move(key);
  }
  o.hidden = m_hiddenMask;
  return o;
}

void PointView::mousePressEvent(QMouseEvent* e) {
  m_lastMouse = e->position().toPoint();
  // A selection tool takes the left button; with Ctrl held the camera does, as always.
  const SelectionTool tool = m_session.tool();
  m_sphereMoving = e->button() == Qt::LeftButton && tool == SelectionTool::Sphere && m_sphere &&
                   (e->modifiers() & Qt::ControlModifier) && (e->modifiers() & Qt::AltModifier);
  if (m_sphereMoving) return;
  if (e->button() == Qt::LeftButton && tool != SelectionTool::Camera && !(e->modifiers() & Qt::ControlModifier)) {
    m_gestureStart = m_lastMouse;
    m_dragged = false;
    if (!drawsShape(tool)) return;
    if (!(tool == SelectionTool::Lasso && m_clickedPolygon)) {
      m_shape.clear();
      m_clickedPolygon = false;
      m_shapeKeys = e->modifiers();
    }
    m_shapeTool = tool;
    if (tool == SelectionTool::Brush) {
      m_shape.push_back(e->position());
      emit shapeDrawn(tool, m_shape, m_shapeKeys, false);
      restart();
    }
    return;
  }
  touchedCamera();
}

void PointView::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() == Qt::LeftButton) m_sphereMoving = false;
  if (e->button() != Qt::LeftButton || !m_gestureStart) return;
  const QPoint end = e->position().toPoint();
  m_gestureStart.reset();
  const SelectionTool tool = m_shapeTool;
  if (!drawsShape(m_session.tool()) || (tool == SelectionTool::Rectangle && !m_dragged)) {
    m_shape.clear();
    restart();
    emit pointClicked(end, e->modifiers());
    return;
  }
  if (tool == SelectionTool::Lasso && !m_dragged) {
    // A click: the polygon's next corner (a double click closes it).
    m_clickedPolygon = true;
    m_shape.push_back(e->position());
    emit shapeDrawn(tool, m_shape, m_shapeKeys, false);
    restart();
    return;
  }
  emit shapeDrawn(tool, m_shape, m_shapeKeys, true);
  m_shape.clear();
  m_clickedPolygon = false;
  restart();
}

void PointView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || !m_clickedPolygon) return;
  // The double click's first click added a corner; its second comes here and closes the polygon.
  m_gestureStart.reset();
  emit shapeDrawn(SelectionTool::Lasso, m_shape, m_shapeKeys, true);
  m_shape.clear();
  m_clickedPolygon = false;
  restart();
}

void PointView::mouseMoveEvent(QMouseEvent* e) {
  const QPoint p = e->position().toPoint();
  const QPoint d = p - m_lastMouse;
  m_lastMouse = p;
  if (m_sphereMoving) {
    emit sphereDragged(d.x(), d.y());
    return;
  }
  if (m_gestureStart) {
    m_dragged = m_dragged || (p - *m_gestureStart).manhattanLength() >= 3;
    if (!drawsShape(m_shapeTool) || !drawsShape(m_session.tool()) || !m_dragged) return;
    switch (m_shapeTool) {
      case SelectionTool::Rectangle: m_shape = {QPointF(*m_gestureStart), e->position()}; break;
      case SelectionTool::Lasso:
        if (m_clickedPolygon) return;  // a drag while clicking corners: nothing
        if (m_shape.empty()) m_shape.push_back(QPointF(*m_gestureStart));
        m_shape.push_back(e->position());
        break;
      default: m_shape.push_back(e->position()); break;
    }
    emit shapeDrawn(m_shapeTool, m_shape, m_shapeKeys, false);
    restart();
    return;
  }
  if (e->buttons() & Qt::LeftButton && !(e->modifiers() & Qt::ShiftModifier)) {
    if (m_flying) {
      m_camera.look(d.x(), d.y());
      cameraMoved();
    } else {
      orbit(d.x(), d.y());
    }
    return;
  } else if (e->buttons() & (Qt::RightButton | Qt::MiddleButton | Qt::LeftButton)) {
    m_camera.pan(d.x(), d.y(), height());
  } else {
    return;
  }
  cameraMoved();
}

void PointView::keyReleaseEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_D && !e->isAutoRepeat()) m_dHeld = false;
  QOpenGLWindow::keyReleaseEvent(e);
}

void PointView::setFrustumBox(std::optional<std::array<Eigen::Vector3d, 8>> box) {
  m_frustumBox = std::move(box);
  restart();
}

void PointView::setSphere(std::optional<std::pair<Eigen::Vector3d, double>> sphere) {
  m_sphere = std::move(sphere);
  restart();
}

void PointView::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_D && !e->isAutoRepeat()) m_dHeld = true;
  if (!m_flying) return passOn(e);
  touchedCamera();
  const double step = 0.02 * m_camera.sceneRadius() * (e->modifiers() & Qt::ShiftModifier ? 5 : 1);
  switch (e->key()) {
    case Qt::Key_W: m_camera.move(step, 0, 0); break;
    case Qt::Key_S: m_camera.move(-step, 0, 0); break;
    case Qt::Key_D: m_camera.move(0, step, 0); break;
    case Qt::Key_A: m_camera.move(0, -step, 0); break;
    case Qt::Key_E: m_camera.move(0, 0, step); break;
    case Qt::Key_Q: m_camera.move(0, 0, -step); break;
    default: return passOn(e);
  }
  cameraMoved();
}

void PointView::passOn(QKeyEvent* e) {
  // A key the view does not use goes where it would go from a widget: up to the main window.
  QCoreApplication::sendEvent(m_widget, e);
}

bool PointView::event(QEvent* e) {
  switch (e->type()) {
    case QEvent::DragEnter:
    case QEvent::DragMove:
    case QEvent::DragLeave:
    case QEvent::Drop:
      // Files dropped on the 3D view open as if dropped on the main window.
      return QCoreApplication::sendEvent(m_widget->window(), e);
    default:
      return QOpenGLWindow::event(e);
  }
}

void PointView::wheelEvent(QWheelEvent* e) {
  if (m_sphere && m_session.tool() == SelectionTool::Sphere) {
    // With Alt, X11 turns the wheel sideways: either axis counts.
    const QPoint a = e->angleDelta();
    const double notches = (a.y() != 0 ? a.y() : a.x()) / 120.0;
    if ((e->modifiers() & Qt::AltModifier) && m_dHeld) {
      emit sphereWheeledAlongView(-notches);  // the wheel forward brings it nearer
      return;
    }
    if (e->modifiers() & Qt::ShiftModifier) {
      emit sphereWheeledRadius(notches);
      return;
    }
  }
  touchedCamera();
  m_camera.zoom(e->angleDelta().y() / 120.0);
  cameraMoved();
}

}  // namespace pcan::gui
