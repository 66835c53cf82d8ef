// MainWindow's annotating input (issue 15): labels by key, Enter for a new group, Delete out of
// every group; region growing by press and drag on a panorama. Each is a call on the document.
#include <QAction>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QSplitter>
#include <QToolButton>
#include <QStatusBar>
#include <algorithm>

#include "gui/app/main_window.h"
#include "gui/app/selection_tools.h"
#include "gui/panels/groups_panel.h"
#include "gui/viewer3d/point_view.h"

namespace pcan::gui {

void MainWindow::buildAnnotatingKeys() {
  // The letters the window's own single-key shortcuts use are no label's.
  QSet<QChar> taken;
  for (const QAction* a : findChildren<QAction*>()) {
    for (const QKeySequence& k : a->shortcuts()) {
      if (k.count() != 1) continue;
      const QKeyCombination c = k[0];
      if (c.keyboardModifiers() == Qt::NoModifier && c.key() >= Qt::Key_A && c.key() <= Qt::Key_Z) {
        taken.insert(QChar(static_cast<char>(c.key())));
      }
    }
  }
  // And the fly camera's keys (W A S D, Q E), which the 3D view reads itself while flying.
  for (const char c : {'W', 'A', 'S', 'D', 'Q', 'E'}) taken.insert(QChar(c));
  m_groupsPanel->offerLabelKeys(taken);
  for (const QChar key : m_groupsPanel->labelKeys().keysOffered()) {
    for (const bool intoLast : {false, true}) {
      auto* a = new QAction(intoLast ? tr("Into the last group of the label on %1").arg(key) : tr("New group with the label on %1").arg(key), this);
      a->setObjectName(QStringLiteral("labelKey%1%2").arg(intoLast ? "Into" : "").arg(key));
      a->setProperty("labelKey", true);
      a->setShortcut(intoLast ? QKeySequence(Qt::AltModifier | Qt::Key(key.unicode())) : QKeySequence(Qt::Key(key.unicode())));
      a->setShortcutContext(Qt::WindowShortcut);
      connect(a, &QAction::triggered, this, [this, key, intoLast] { labelKeyPressed(key, intoLast); });
      addAction(a);
    }
  }
  // In the views only: the groups panel's label editor keeps its Enter, the filter its Delete.
  auto viewKey = [this](const char* name, const QString& text, QList<QKeySequence> keys, auto slot) {
    auto* a = new QAction(text, m_splitter);
    a->setObjectName(name);
    a->setShortcuts(keys);
    a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(a, &QAction::triggered, this, slot);
    m_splitter->addAction(a);
  };
  viewKey("newGroupKey", tr("Selection into a new group (in the views)"), {Qt::Key_Return, Qt::Key_Enter},
          [this] { m_groupsPanel->addGroupFromSelection(); });
  viewKey("removeKey", tr("Selection out of every group (in the views)"), {Qt::Key_Delete, Qt::Key_Backspace},
          [this] { action("removeFromGroups")->trigger(); });
}

void MainWindow::labelKeyPressed(QChar key, bool intoLast) {
  document::Document* doc = m_session.document();
  if (!doc || !action("addGroup")->isEnabled()) return;  // nothing open, or a save or export under way
  const std::optional<QString> label = m_groupsPanel->labelKeys().labelFor(key);
  if (!label) {
    statusBar()->showMessage(tr("No label on %1: load a label list (File menu) or type labels on groups").arg(key), 5000);
    return;
  }
  if (doc->selection().empty()) {
    // Nothing selected: the key labels the checked groups.
    const std::vector<std::uint32_t> checked = doc->annotation().selectedGroups();
    if (checked.empty()) {
      statusBar()->showMessage(tr("Select points, or check groups, before pressing a label's key"), 5000);
      return;
    }
    if (auto s = doc->annotation().setLabel(checked, label->toStdString()); !s) {
      showError(tr("Label"), QString::fromStdString(s.error().describe()));
    } else {
      statusBar()->showMessage(tr("%n group(s) labelled %1", nullptr, static_cast<int>(checked.size())).arg(*label), 4000);
    }
    return;
  }
  std::size_t refused = 0;
  auto id = intoLast ? doc->addSelectionToLastLabelled(label->toStdString(), &refused)
                     : doc->addSelectionAsNewInstance(label->toStdString(), &refused);
  if (!id) {
    showError(tr("Label %1").arg(*label), QString::fromStdString(id.error().describe()));
    return;
  }
  doc->clearSelection();
  const annotation::Group* g = doc->annotation().group(id.value());
  const QString name = g ? QString::fromStdString(g->attributes.name) : *label;
  statusBar()->showMessage(refused ? tr("Into %1; %2 points stayed in locked groups").arg(name).arg(refused)
                                   : tr("Into %1").arg(name),
                           5000);
}

namespace {

selection::Similarity similarityOf(SelectionTool tool) {
  return tool == SelectionTool::GrowNormal ? selection::Similarity::Normal : selection::Similarity::Colour;
}

// Maps whose colour hierarchies are built as soon as a document opens (32 bytes a pixel, 44 while
// building); larger sets are built when a region tool is chosen.
constexpr std::size_t kPixelsPreparedAtOpen = 12'000'000;

}  // namespace

void MainWindow::prepareRegionGrowing() {
  document::Document* doc = m_session.document();
  if (!doc || doc->dataset().maps.empty()) return;
  std::size_t pixels = 0;
  for (const core::PanoramicMap& m : doc->dataset().maps) pixels += m.pixelCount();
  const bool chosen = isGrowing(m_session.tool());
  const selection::Similarity similarity = chosen ? similarityOf(m_session.tool()) : selection::Similarity::Colour;
  if (!chosen && pixels > kPixelsPreparedAtOpen) return;
  if (similarity == selection::Similarity::Normal && !doc->dataset().cloud.hasNormals()) return;
  bool& prepared = m_growPrepared[similarity == selection::Similarity::Normal];
  if (prepared) return;
  prepared = true;
  doc->indexes().prepareRegionHierarchies(similarity);
}

void MainWindow::growPressed(std::size_t map, std::uint32_t pixel, Qt::KeyboardModifiers keys) {
  document::Document* doc = m_session.document();
  m_regionDrag.reset();
  if (!doc || !isGrowing(m_session.tool())) return;
  // Waits only if the hierarchy is still being built (the first press right after opening).
  auto drag = document::RegionDrag::start(*doc, map, pixel, similarityOf(m_session.tool()), combineModeFor(keys));
  if (!drag) {
    statusBar()->showMessage(tr("Region growing: %1").arg(QString::fromStdString(drag.error().message)), 5000);
    return;
  }
  m_regionDrag.emplace(std::move(drag).value());
  growDragged(0, 1);
}

void MainWindow::growDragged(double distance, double diagonal) {
  if (!m_regionDrag) return;
  const bool colour = m_regionDrag->similarity() == selection::Similarity::Colour;
  const double threshold =
      colour ? selection::thresholdForDrag(distance, diagonal, m_growRanges.colourLow, m_growRanges.colourHigh)
             : selection::thresholdForDrag(distance, diagonal, m_growRanges.normalLow, m_growRanges.normalHigh);
  m_regionDrag->dragTo(threshold);
  statusBar()->showMessage(colour ? tr("Colour distance up to %1: %2 pixels").arg(threshold, 0, 'f', 1).arg(m_regionDrag->regionPixels())
                                  : tr("Normal angle up to %1\u00b0: %2 pixels").arg(threshold, 0, 'f', 1).arg(m_regionDrag->regionPixels()));
}

void MainWindow::editSelectionSettings() {
  QDialog dialog(this);
  dialog.setObjectName("SelectionSettingsDialog");
  dialog.setWindowTitle(tr("Selection settings"));
  auto spin = [](double value, double top, const QString& suffix) {
    auto* s = new QDoubleSpinBox;
    s->setRange(0, top);
    s->setDecimals(1);
    s->setValue(value);
    s->setSuffix(suffix);
    return s;
  };
  GrowRanges& r = m_growRanges;
  QDoubleSpinBox* colourLow = spin(r.colourLow, 441.7, {});
  QDoubleSpinBox* colourHigh = spin(r.colourHigh, 441.7, {});
  QDoubleSpinBox* normalLow = spin(r.normalLow, 180, QStringLiteral("\u00b0"));
  QDoubleSpinBox* normalHigh = spin(r.normalHigh, 180, QStringLiteral("\u00b0"));
  auto* form = new QFormLayout(&dialog);
  form->addRow(new QLabel(tr("Region growing: the threshold at the seed and at the map's diagonal from it")));
  form->addRow(tr("Colour distance at the seed"), colourLow);
  form->addRow(tr("Colour distance at the diagonal"), colourHigh);
  form->addRow(tr("Normal angle at the seed"), normalLow);
  form->addRow(tr("Normal angle at the diagonal"), normalHigh);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, &dialog, [=] {
    const GrowRanges defaults;
    colourLow->setValue(defaults.colourLow);
    colourHigh->setValue(defaults.colourHigh);
    normalLow->setValue(defaults.normalLow);
    normalHigh->setValue(defaults.normalHigh);
  });
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return;
  r = {colourLow->value(), std::max(colourLow->value(), colourHigh->value()), normalLow->value(),
       std::max(normalLow->value(), normalHigh->value())};
  saveSettings();
}

void MainWindow::shapeDrawn(SelectionTool tool, const std::vector<QPointF>& shape, Qt::KeyboardModifiers keys,
                            bool finished) {
  document::Document* doc = m_session.document();
  if (!doc) return;
  if (!m_screenDrag) {
    resetFrustum();  // a new shape: the last rectangle's frustum is done with
    auto drag = document::ScreenDrag::start(*doc, m_pointView->camera(), screenOptionsFor(tool), combineModeFor(keys));
    if (!drag) {
      showError(tr("Selection"), QString::fromStdString(drag.error().describe()));
      return;
    }
    m_screenDrag.emplace(std::move(drag).value());
  }
  drawShape(*m_screenDrag, tool, shape, m_pointView->brushRadius());
  if (!finished) return;
  const std::optional<std::pair<double, double>> depths = selection::frustumDepths(m_screenDrag->answer());
  if (tool == SelectionTool::Rectangle && shape.size() == 2 && depths) {
    // The thesis's frustum: near and far at the points inside, its depth narrowed by the slider.
    m_frustum.emplace(Frustum{std::move(*m_screenDrag), m_pointView->camera(), rectangleEdges(shape.front(), shape.back()),
                              depths->first, depths->second});
    const QSignalBlocker quiet(m_frustumDepth);
    m_frustumDepth->setValue(1000);
    m_frustumDepth->setEnabled(true);
    m_frustumReset->setEnabled(true);
    frustumDepthChanged(1000);
  }
  m_screenDrag.reset();
}

selection::ViewOptions MainWindow::screenOptionsFor(SelectionTool tool) const {
  // The rectangle: the thesis's frustum, every point inside at every depth. The lasso and the
  // brush: what shows (PointFootprint: as OpenGL draws the points), or every depth with Through.
  selection::ViewOptions options = m_pointView->drawnOptions();
  options.visibleOnly = tool != SelectionTool::Rectangle && !action("selectThrough")->isChecked();
  return options;
}

void MainWindow::prepareScreenTool() {
  document::Document* doc = m_session.document();
  if (!doc || !drawsShape(m_session.tool()) || !m_pointView->widget()->isVisible()) return;
  doc->indexes().prepareScreenIndex(m_pointView->camera(), screenOptionsFor(m_session.tool()));
}

void MainWindow::frustumDepthChanged(int permille) {
  if (!m_frustum) return;
  Frustum& f = *m_frustum;
  const double far = f.nearM + (f.farM - f.nearM) * permille / 1000.0;
  f.drag.rectangle(f.edges.x0, f.edges.y0, f.edges.x1, f.edges.y1, std::pair{f.nearM, far});
  const std::array<QPointF, 4> corners{QPointF(f.edges.x0, f.edges.y0), QPointF(f.edges.x1, f.edges.y0),
                                       QPointF(f.edges.x1, f.edges.y1), QPointF(f.edges.x0, f.edges.y1)};
  std::array<Eigen::Vector3d, 8> box;
  for (std::size_t k = 0; k < 4; ++k) {
    box[k] = selection::unproject(f.camera, corners[k].x(), corners[k].y(), f.nearM);
    box[k + 4] = selection::unproject(f.camera, corners[k].x(), corners[k].y(), far);
  }
  m_pointView->setFrustumBox(box);
  statusBar()->showMessage(tr("Frustum %1 to %2 m deep: %3 points").arg(f.nearM, 0, 'f', 2).arg(far, 0, 'f', 2).arg(f.drag.answer().ids.size()), 4000);
}

void MainWindow::resetFrustum() {
  m_frustum.reset();
  if (m_pointView) m_pointView->setFrustumBox(std::nullopt);
  if (m_frustumDepth) {
    const QSignalBlocker quiet(m_frustumDepth);
    m_frustumDepth->setValue(1000);
    m_frustumDepth->setEnabled(false);
    m_frustumReset->setEnabled(false);
  }
}

void MainWindow::placeSphere(std::optional<std::uint32_t> atPoint, Qt::KeyboardModifiers keys) {
  document::Document* doc = m_session.document();
  if (!doc) return;
  if (!atPoint) {
    statusBar()->showMessage(tr("Sphere: no point there (click on a point to place it)"), 4000);
    return;
  }
  const core::PointCloud& cloud = doc->dataset().cloud;
  const core::Vec3f& p = cloud.positions[*atPoint];
  const Eigen::Vector3d centre = cloud.origin + Eigen::Vector3d(p.x, p.y, p.z);
  m_sphere.reset();  // a new sphere meets the selection as it is now
  m_sphere.emplace(*doc, centre, m_sphereRadius->value(), combineModeFor(keys), m_pointView->drawnOptions());
  m_pointView->setSphere(std::pair{m_sphere->centre(), m_sphere->radius()});
}

}  // namespace pcan::gui
