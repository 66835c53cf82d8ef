// The window as a person uses it (issue 14), under Xvfb with Mesa's software OpenGL: real mouse
// and key events (QTest), asserted on the document's state and on pixels of grabbed frames.
// The room is simulated (3 scans of 120 x 240) into a fresh folder; QSettings and journals go to
// test locations, never the user's.

#include <QAbstractItemView>
#include <QColorDialog>
#include <QCompleter>
#include <QDir>
#include <QDoubleSpinBox>
#include <QWheelEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QUrl>
#include <QProcess>
#include <QPushButton>
#include <QScreen>
#include <QSlider>
#include <QStandardPaths>
#include <QToolButton>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <csignal>
#include <functional>
#include <map>
#include <memory>

#include "gui/app/application.h"
#include "gui/app/main_window.h"
#include "gui/panels/group_list_model.h"
#include "gui/panels/groups_panel.h"
#include "gui/panels/segmentation_panel.h"
#include "gui/tasks/task_runner.h"
#include "gui/panorama/panorama_view.h"
#include "gui/viewer3d/membership.h"
#include "gui/viewer3d/point_view.h"
#include "io/ply/ply_reader.h"
#include "io/ptx/ptx_writer.h"
#include "selection/camera.h"
#include "selection/region_growing.h"
#include "selection/screen_selection.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"

using namespace pcan;

namespace {

constexpr core::Rgb8 kMagenta{255, 0, 255};

// The points of scan 0 in a patch of rows and columns: a piece of one wall or the floor.
std::vector<std::uint32_t> patchOfScan0(const core::PointCloud& cloud, std::uint32_t row0, std::uint32_t row1,
                                        std::uint32_t col0, std::uint32_t col1) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    if (cloud.scanIndex[i] == 0 && cloud.row[i] >= row0 && cloud.row[i] < row1 && cloud.col[i] >= col0 &&
        cloud.col[i] < col1) {
      ids.push_back(i);
    }
  }
  return ids;
}

// Runs `act` on the next modal dialog of type D once it is open (a colour or file dialog).
template <typename D>
void whenOpen(std::function<void(D&)> act, int tries = 0) {
  QTimer::singleShot(50, [act = std::move(act), tries]() mutable {
    if (auto* d = qobject_cast<D*>(QApplication::activeModalWidget())) {
      act(*d);
    } else if (tries < 200) {
      whenOpen<D>(std::move(act), tries + 1);
    } else {
      QWidget* modal = QApplication::activeModalWidget();
      qWarning("no %s opened in 10 s (the modal widget: %s)", D::staticMetaObject.className(),
               modal ? modal->metaObject()->className() : "none");
    }
  });
}

// Answers the next modal dialog (a message box) with `button`, and keeps its text.
struct DialogAnswer {
  QString text;
  bool seen = false;
  void arm(QMessageBox::StandardButton button) {
    whenOpen<QMessageBox>([this, button](QMessageBox& box) {
      seen = true;
      text = box.text() + "\n" + box.informativeText();
      if (QAbstractButton* b = box.button(button)) {
        QTest::mouseClick(b, Qt::LeftButton);
      } else {
        box.reject();
      }
    });
  }
};

// Types `path` into a file dialog, as a person does, and accepts it. (selectFile() picks nothing
// until the dialog's model has read the folder, which it does in the background.)
void choose(QFileDialog& d, const QString& path) {
  auto* name = d.findChild<QLineEdit*>("fileNameEdit");
  if (!name) return;
  d.setDirectory(QFileInfo(path).absolutePath());
  name->setText(QFileInfo(path).fileName());
  static_cast<QDialog&>(d).accept();  // QFileDialog's own accept() is protected
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir m_dir;
  QString m_room;  // one PTX holding the three scans
  std::uint32_t m_rows = 120, m_cols = 240;
  simulation::Scene m_scene;  // the room's truth: its surfaces, and each scan pixel's
  std::vector<core::Array<std::uint32_t>> m_pixelInstances;

  // The true surface (instance id, 0 for none) of every point of the room as the window opened it.
  std::vector<std::uint32_t> trueSurfaces(const core::Dataset& d) const { return trueSurfaces(d, m_pixelInstances); }
  static std::vector<std::uint32_t> trueSurfaces(const core::Dataset& d,
                                                 const std::vector<core::Array<std::uint32_t>>& pixelInstances) {
    std::vector<std::uint32_t> out(d.cloud.pointCount(), 0);
    for (std::size_t k = 0; k < d.maps.size(); ++k) {
      const core::PanoramicMap& m = d.maps[k];
      for (std::uint32_t pixel = 0; pixel < m.pixelCount(); ++pixel) {
        if (m.pointIndex[pixel] < 0) continue;
        // Maps are row-major; the simulator's instances come column by column.
        out[static_cast<std::size_t>(m.pointIndex[pixel])] = pixelInstances[k][(pixel % m.cols) * m.rows + pixel / m.cols];
      }
    }
    return out;
  }
  // Intersection over union of a selection (sorted) and the points whose truth `isIt` accepts.
  template <typename Accept>
  static double iou(const std::vector<std::uint32_t>& selected, const std::vector<std::uint32_t>& truth, const Accept& isIt) {
    std::size_t inBoth = 0, inTruth = 0;
    for (std::uint32_t p = 0; p < truth.size(); ++p) inTruth += isIt(truth[p]);
    for (std::uint32_t p : selected) inBoth += isIt(truth[p]);
    const std::size_t inEither = inTruth + selected.size() - inBoth;
    return inEither ? static_cast<double>(inBoth) / static_cast<double>(inEither) : 0;
  }

  // A copy of the room of its own for each test, so that no test finds another's journal.
  QString freshRoom() {
    static int copies = 0;
    const QString path = m_dir.path() + QStringLiteral("/room-%1.ptx").arg(++copies);
    return QFile::copy(m_room, path) ? path : QString();
  }

  std::unique_ptr<gui::MainWindow> openWindow(const QStringList& paths) {
    auto w = std::make_unique<gui::MainWindow>();
    w->show();
    w->activateWindow();  // window shortcuts need the active window
    if (!QTest::qWaitForWindowActive(w.get())) return nullptr;
    w->openFiles(paths);
    if (!QTest::qWaitFor([&] { return w->session().document() != nullptr; }, 60000)) return nullptr;
    return w;
  }

  static bool isMagenta(QRgb c) { return qRed(c) > 200 && qGreen(c) < 60 && qBlue(c) > 200; }
  // The selection's highlight: three quarters of the way from a point's colour to (255, 217, 0).
  static bool isHighlighted(QRgb c) { return qRed(c) >= 185 && qGreen(c) >= 155 && qBlue(c) <= 70; }
  static std::size_t magentaPixels(const QImage& frame) {
    std::size_t n = 0;
    for (int y = 0; y < frame.height(); ++y) {
      for (int x = 0; x < frame.width(); ++x) n += isMagenta(frame.pixel(x, y));
    }
    return n;
  }
  // The view's next frame, of every point (the view is a window of its own: its frame is drawn
  // when its update request comes, and read back after).
  static QImage everythingDrawn(gui::PointView& view) {
    // Until the last frame drawn is a complete one: a timer (the first view framed again after a
    // resize) may start the picture over after a complete frame, before the grab.
    for (int attempt = 0; attempt < 10; ++attempt) {
      view.drawEverythingNextFrame();
      bool drawn = false;
      const auto c = connect(&view, &gui::PointView::frameDrawn, [&](double, std::size_t, bool complete) { drawn |= complete; });
      view.update();
      const bool ok = QTest::qWaitFor([&] { return drawn; }, 20000);
      disconnect(c);
      if (!ok) return {};
      if (view.complete()) return view.grabFramebuffer();
    }
    return {};
  }

  // Of the pixels inside `inner` (its last row and column left out) of the view's next complete
  // frame, how many show a point, and how many of those the selection's highlight.
  static std::pair<std::size_t, std::size_t> highlightedInside(gui::PointView& view, QRect inner) {
    const QImage frame = everythingDrawn(view);
    const double ratio = view.devicePixelRatio();
    std::size_t drawn = 0, yellow = 0;
    for (int y = inner.top(); y < inner.bottom(); ++y) {
      for (int x = inner.left(); x < inner.right(); ++x) {
        const QRgb c = frame.pixel(static_cast<int>(x * ratio), static_cast<int>(y * ratio));
        if (c == QColor(38, 40, 46).rgb()) continue;  // the background
        ++drawn;
        yellow += isHighlighted(c);
      }
    }
    return {drawn, yellow};
  }

  // Of every `stride`-th of `points` that lands inside the frame, how many are drawn in a colour
  // `matches` accepts: the group's colour is where its points are.
  struct Showing {
    std::size_t onScreen = 0, matching = 0;
  };
  static Showing pointsShowing(const QImage& frame, gui::PointView& view, const core::PointCloud& cloud,
                               const std::vector<std::uint32_t>& points, std::size_t stride,
                               const std::function<bool(QRgb)>& matches) {
    const selection::Camera camera = view.camera();
    const selection::Projector projector(camera, cloud);
    const double ratio = view.devicePixelRatio();
    Showing s;
    for (std::size_t k = 0; k < points.size(); k += stride) {
      const auto sp = projector.project(cloud.positions[points[k]]);
      if (!sp || sp->x < 1 || sp->y < 1 || sp->x >= camera.width - 1 || sp->y >= camera.height - 1) continue;
      ++s.onScreen;
      s.matching += matches(frame.pixel(static_cast<int>(sp->x * ratio), static_cast<int>(sp->y * ratio)));
    }
    return s;
  }

  // With PCAN_TEST_SHOTS set, the window as the screen shows it, into that folder (to look at).
  static void shoot(gui::MainWindow& w, const QString& name) {
    const QString folder = qEnvironmentVariable("PCAN_TEST_SHOTS");
    if (folder.isEmpty()) return;
    QDir().mkpath(folder);
    (void)everythingDrawn(w.pointView());  // the overlays of the last change drawn too
    QApplication::processEvents();
    QPixmap picture = w.screen()->grabWindow(w.winId());
    if (picture.isNull()) picture = w.grab();
    QVERIFY2(picture.save(folder + "/" + name), qPrintable(folder + "/" + name));
  }

  // The first view cuts the ceiling away (View > Cut away the ceiling, key K): the points a test
  // looks for may be near it (scan 0's patch reaches 2.8 m, and whether those are on screen
  // depends on the view's shape, so on the fonts the panels are laid out with).
  static bool showTheCeiling(gui::MainWindow& w) {
    if (w.action("cutCeiling")->isChecked()) QTest::keyClick(&w, Qt::Key_K);
    return !w.action("cutCeiling")->isChecked();
  }

  // A group of a patch of scan 0, coloured magenta, made as a person does: the selection, then
  // the panel's "Add group" button.
  std::uint32_t makeMagentaGroup(gui::MainWindow& w) {
    document::Document& doc = *w.session().document();
    document::TemporarySelection s;
    s.points = patchOfScan0(doc.dataset().cloud, 20, 60, 60, 110);
    doc.select(s, selection::CombineMode::Replace);
    auto* add = w.groupsPanel().findChild<QPushButton*>("addGroup");
    if (!add) return 0;
    QTest::mouseClick(add, Qt::LeftButton);
    if (doc.annotation().groups().size() != 1) return 0;
    const std::uint32_t id = doc.annotation().groups().begin()->first;
    const std::uint32_t ids[1] = {id};
    if (!doc.annotation().setColour(ids, kMagenta)) return 0;
    return id;
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QVERIFY(m_dir.isValid());
    qputenv("XDG_STATE_HOME", (m_dir.path() + "/state").toUtf8());  // journals of inputs we cannot write beside
    simulation::ScanSettings settings;
    settings.rows = m_rows;
    settings.cols = m_cols;
    m_scene = simulation::makeFurnishedRoom(7);
    auto scans = simulation::simulateScans(m_scene, simulation::furnishedRoomScanners(3, 7), settings);
    QVERIFY(scans.ok());
    m_pixelInstances = scans.value().pixelInstances;
    m_room = m_dir.path() + "/room.ptx";
    QVERIFY(io::writePtx(m_room.toStdString(), scans.value().dataset).ok());
  }

  void opensTheRoomWithATabPerScanUpright() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    QCOMPARE(w->panoramaTabs().count(), 3);
    for (int i = 0; i < 3; ++i) {
      const gui::PanoramaView* p = w->panorama(i);
      QVERIFY(p);
      QCOMPARE(p->picture().width(), m_cols);
      QCOMPARE(p->picture().height(), m_rows);
      // Upright: the picture's top row shows the ceiling's pixels, above the scanner (the
      // simulator writes elevation rising with the row).
      QVERIFY(p->picture().layout().flipRows);
    }
    QCOMPARE(w->session().document()->dataset().cloud.pointCount(), w->session().document()->annotation().pointCount());
    QVERIFY(!w->isWindowModified());
  }

  void aGroupShowsInItsColourIn3DAndInThePanorama() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    const std::uint32_t id = makeMagentaGroup(*w);
    QVERIFY(id != 0);
    document::Document& doc = *w->session().document();
    QVERIFY(doc.selection().empty());  // taken into the group
    const std::vector<std::uint32_t> points = doc.annotation().pointsOf(id);
    QVERIFY(points.size() > 500);
    QVERIFY(w->isWindowModified());

    // 3D, the cloud hidden (View > Hide the cloud, key H): only the group is drawn, so every one
    // of its points on screen is magenta, and nothing else is.
    QTest::keyClick(w.get(), Qt::Key_H);
    QVERIFY(w->action("hideCloud")->isChecked());
    QVERIFY(showTheCeiling(*w));
    gui::PointView& view = w->pointView();
    const QImage frame = everythingDrawn(view);
    const auto [onScreen, magenta] = pointsShowing(frame, view, doc.dataset().cloud, points, 7, isMagenta);
    QVERIFY2(onScreen > 50, qPrintable(QString("%1 of the group's points on screen").arg(onScreen)));
    QVERIFY2(magenta >= onScreen * 95 / 100, qPrintable(QString("%1 of %2 magenta").arg(magenta).arg(onScreen)));
    QVERIFY(magentaPixels(frame) > onScreen / 2);

    // Undo (Ctrl+Z) takes the colour back: the same pixels are no longer magenta.
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(magentaPixels(everythingDrawn(view)), std::size_t{0});
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo: magenta again
    QCOMPARE(doc.annotation().group(id)->attributes.colour, kMagenta);

    // Hidden (its Show box in the panel unchecked), the group is drawn as the cloud is: not at all.
    const std::uint32_t ids[1] = {id};
    QVERIFY(doc.annotation().setVisible(ids, false).ok());
    QCOMPARE(magentaPixels(everythingDrawn(view)), std::size_t{0});
    QVERIFY(doc.annotation().setVisible(ids, true).ok());

    // The panorama of scan 0: the group's pixels are blended with magenta, on screen too.
    w->panoramaTabs().setCurrentIndex(0);
    gui::PanoramaView* pano = w->panorama(0);
    QVERIFY(QTest::qWaitForWindowExposed(pano));
    const QImage shown = pano->grab().toImage();
    const core::PointCloud& cloud = doc.dataset().cloud;
    // Pixels two inside the patch's edge: a picture shrunk to fit blends the edge with its
    // neighbours, whatever the view's size.
    std::uint32_t top = UINT32_MAX, bottom = 0, left = UINT32_MAX, right = 0;
    for (std::uint32_t p : points) {
      top = std::min(top, cloud.row[p]), bottom = std::max(bottom, cloud.row[p]);
      left = std::min(left, cloud.col[p]), right = std::max(right, cloud.col[p]);
    }
    std::size_t tinted = 0, checked = 0;
    for (std::size_t k = 0; k < points.size(); k += 11) {
      const std::uint32_t row = cloud.row[points[k]], col = cloud.col[points[k]];
      if (row < top + 2 || row + 2 > bottom || col < left + 2 || col + 2 > right) continue;
      const std::uint32_t pixel = row * m_cols + col;
      const QPointF at = pano->widgetPositionOf(pixel) * pano->devicePixelRatioF();
      const QRgb c = shown.pixel(at.toPoint());
      ++checked;
      tinted += qRed(c) > qGreen(c) + 60 && qBlue(c) > qGreen(c) + 60;
    }
    QVERIFY2(tinted >= checked * 95 / 100, qPrintable(QString("%1 of %2 tinted").arg(tinted).arg(checked)));
    // A pixel of no group (scan 0's far corner of the picture) keeps the scan's own colour.
    const auto [x, y] = pano->picture().pictureOf(5 * m_cols + 5);
    const QRgb plain = pano->picture().pixels()[y * m_cols + x];
    QVERIFY(!(qRed(plain) > qGreen(plain) + 60 && qBlue(plain) > qGreen(plain) + 60));
  }

  // Operations > Detect planes (Ctrl+P): detected on a worker, then applied by a second job that
  // plans the step on a worker with edits blocked; the planes are groups in 3D and in the
  // panorama, and one Ctrl+Z takes them all back.
  void detectedPlanesAreAppliedOffTheWindowsThreadAsOneStep() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    bool sawApplying = false, blockedWhileApplying = true;
    connect(&w->tasks(), &gui::TaskRunner::started, this, [&](const QString& title) {
      if (!title.contains("Applying")) return;
      sawApplying = true;
      blockedWhileApplying = !w->action("undo")->isEnabled() && !w->action("addGroup")->isEnabled() &&
                             !w->groupsPanel().isEnabled();
    });
    QTest::keyClick(w.get(), Qt::Key_P, Qt::ControlModifier);
    QTRY_VERIFY_WITH_TIMEOUT(!doc.annotation().groups().empty(), 60000);
    w->tasks().wait();
    QVERIFY(sawApplying);
    QVERIFY(blockedWhileApplying);
    QVERIFY(w->action("addGroup")->isEnabled());  // and unblocked after
    const std::size_t planes = doc.annotation().groups().size();
    QVERIFY2(planes >= 4, qPrintable(QString("%1 planes").arg(planes)));  // floor, ceiling, walls at least
    QCOMPARE(doc.annotation().undoSteps().size(), std::size_t{1});

    // The largest plane, magenta and the only group shown, the cloud hidden and the ceiling not
    // cut away (the largest may be the ceiling): its points are magenta in 3D.
    const auto largest = std::max_element(doc.annotation().groups().begin(), doc.annotation().groups().end(),
                                          [](const auto& a, const auto& b) { return a.second.pointCount < b.second.pointCount; });
    const std::uint32_t id = largest->first;
    const std::uint32_t ids[1] = {id};
    QVERIFY(doc.annotation().setColour(ids, kMagenta).ok());
    std::vector<std::uint32_t> others;
    for (const auto& [other, g] : doc.annotation().groups()) {
      if (other != id) others.push_back(other);
    }
    QVERIFY(doc.annotation().setVisible(others, false).ok());
    QTest::keyClick(w.get(), Qt::Key_H);
    QVERIFY(showTheCeiling(*w));
    gui::PointView& view = w->pointView();
    const auto [onScreen, magenta] =
        pointsShowing(everythingDrawn(view), view, doc.dataset().cloud, doc.annotation().pointsOf(id), 13, isMagenta);
    QVERIFY2(onScreen > 50, qPrintable(QString("%1 on screen").arg(onScreen)));
    QVERIFY2(magenta >= onScreen * 9 / 10, qPrintable(QString("%1 of %2 magenta").arg(magenta).arg(onScreen)));

    // Undo the colour, then the planes: one step takes every plane back.
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(doc.annotation().groups().empty());
    QCOMPARE(magentaPixels(everythingDrawn(view)), std::size_t{0});
  }

  void renameLabelLockHideDeleteEachUndoneAndRedone() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    const std::uint32_t id = makeMagentaGroup(*w);
    QVERIFY(id != 0);
    document::Document& doc = *w->session().document();
    QTableView& table = w->groupsPanel().view();
    QAbstractItemModel* model = table.model();
    auto cell = [&](int column) { return model->index(0, column); };

    // Rename: click the name, F2 (the editing key), type, Enter.
    const auto startEditing = [&](int column) {
      QTest::mouseClick(table.viewport(), Qt::LeftButton, {}, table.visualRect(cell(column)).center());
      QTest::keyClick(&table, Qt::Key_F2);
    };
    startEditing(gui::GroupListModel::Name);
    auto* editor = table.findChild<QLineEdit*>();

    QVERIFY(editor);
    editor->selectAll();
    QTest::keyClicks(editor, "north wall");
    QCOMPARE(editor->text(), QString("north wall"));
    QTest::keyClick(editor, Qt::Key_Return);
    // The delegate commits on the next turn of the event loop, as it does for a person.
    QTRY_VERIFY2(doc.annotation().group(id)->attributes.name == "north wall", doc.annotation().group(id)->attributes.name.c_str());

    // Label, with completion from the labels in use: a second group labelled "wall" first.
    document::TemporarySelection s;
    s.points = patchOfScan0(doc.dataset().cloud, 70, 90, 150, 170);
    doc.select(s, selection::CombineMode::Replace);
    QTest::keyClick(w.get(), Qt::Key_G, Qt::ControlModifier);  // Selection into a new group
    QCOMPARE(doc.annotation().groups().size(), std::size_t{2});
    const std::uint32_t second = doc.annotation().groups().rbegin()->first;
    const std::uint32_t secondIds[1] = {second};
    QVERIFY(doc.annotation().setLabel(secondIds, "wall").ok());
    QVERIFY(w->groupsPanel().completions().contains("wall"));
    startEditing(gui::GroupListModel::Label);
    editor = table.findChild<QLineEdit*>();
    QVERIFY(editor && editor->completer());
    QTest::keyClicks(editor, "wa");
    QTRY_VERIFY(editor->completer()->completionCount() >= 1);
    QCOMPARE(editor->completer()->currentCompletion(), QString("wall"));
    editor->completer()->popup()->hide();
    editor->setText(editor->completer()->currentCompletion());
    QTest::keyClick(editor, Qt::Key_Return);
    QTRY_VERIFY(doc.annotation().group(id)->attributes.label == "wall");

    // Lock and hide by their check boxes (a click on the cell's box toggles it).
    auto toggle = [&](int column) {
      const QRect r = table.visualRect(cell(column));
      QTest::mouseClick(table.viewport(), Qt::LeftButton, {}, QPoint(r.left() + 10, r.center().y()));
    };
    toggle(gui::GroupListModel::Locked);
    QVERIFY(doc.annotation().group(id)->attributes.locked);
    toggle(gui::GroupListModel::Shown);
    QVERIFY(!doc.annotation().group(id)->attributes.visible);

    // Undo (Ctrl+Z), step by step from the last: the lock (hiding is view state, not a step),
    // this label, the second group's label, the second group, the name.
    const auto ctrlZ = [&] { QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier); };
    QVERIFY2(w->action("undo")->text().contains("lock"), qPrintable(w->action("undo")->text()));
    ctrlZ();
    QVERIFY(!doc.annotation().group(id)->attributes.locked);
    QVERIFY(!doc.annotation().group(id)->attributes.visible);  // kept across undo
    ctrlZ();
    QCOMPARE(doc.annotation().group(id)->attributes.label, std::string());
    ctrlZ();
    ctrlZ();
    QCOMPARE(doc.annotation().groups().size(), std::size_t{1});
    ctrlZ();
    QCOMPARE(doc.annotation().group(id)->attributes.name, std::string("Group_") + std::to_string(id));
    // Redo (Ctrl+Shift+Z) all but the lock.
    for (int i = 0; i < 4; ++i) QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(doc.annotation().group(id)->attributes.name, std::string("north wall"));
    QCOMPARE(doc.annotation().group(id)->attributes.label, std::string("wall"));
    QCOMPARE(doc.annotation().groups().size(), std::size_t{2});

    // Delete with the row's button; undo brings it back whole.
    const std::size_t before = doc.annotation().group(id)->pointCount;
    QTest::mouseClick(table.viewport(), Qt::LeftButton, {}, table.visualRect(cell(gui::GroupListModel::Delete)).center());
    QVERIFY(!doc.annotation().group(id));
    QCOMPARE(model->rowCount(), 1);
    ctrlZ();
    QVERIFY(doc.annotation().group(id));
    QCOMPARE(doc.annotation().group(id)->pointCount, before);
    QCOMPARE(model->rowCount(), 2);
    // Closing with unsaved work asks; Discard closes.
    DialogAnswer answer;
    answer.arm(QMessageBox::Discard);
    QVERIFY(w->close());
    QVERIFY(answer.seen);
    QVERIFY(answer.text.contains("not saved"));
  }

  // The colour box: a click opens the colour dialog; the colour chosen there is the
  // group's, in the panel's box and in 3D, and Ctrl+Z takes it back.
  // The selection is highlighted in 3D, and group ids past 15 bits (the view then keeps each
  // point's group and selection in 32 bits instead of 16: membership.h) show as the others do.
  void theSelectionAndGroupsPastSixteenBitsShowIn3D() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    QVERIFY(showTheCeiling(*w));
    gui::PointView& view = w->pointView();
    view.fitView();  // by hand: a resize (the panel filling with groups) keeps the camera where it is
    const core::PointCloud& cloud = doc.dataset().cloud;
    // Every point, of every scan, in a box about scan 0's patch on a wall: no unselected point
    // of the same surface comes between the camera and a selected one.
    const std::vector<std::uint32_t> patch = patchOfScan0(cloud, 20, 60, 60, 110);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
    for (std::uint32_t p : patch) {
      const Eigen::Vector3f v(cloud.positions[p].x, cloud.positions[p].y, cloud.positions[p].z);
      lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    }
    lo.array() -= 0.05f, hi.array() += 0.05f;
    document::TemporarySelection s;
    for (std::uint32_t p = 0; p < cloud.pointCount(); ++p) {
      const Eigen::Vector3f v(cloud.positions[p].x, cloud.positions[p].y, cloud.positions[p].z);
      if ((v.array() >= lo.array()).all() && (v.array() <= hi.array()).all()) s.points.push_back(p);
    }
    QVERIFY(s.points.size() > 500);
    // Looked for away from the box's sides (but for the wall's own thin one), where an unselected
    // point next to it may cover a selected one's pixel from some cameras.
    std::vector<std::uint32_t> inner;
    for (std::uint32_t p : s.points) {
      const Eigen::Vector3f v(cloud.positions[p].x, cloud.positions[p].y, cloud.positions[p].z);
      bool inside = true;
      for (int axis = 0; axis < 3; ++axis) {
        if (hi[axis] - lo[axis] < 0.5f) continue;
        inside = inside && v[axis] >= lo[axis] + 0.15f && v[axis] <= hi[axis] - 0.15f;
      }
      if (inside) inner.push_back(p);
    }
    QVERIFY(inner.size() > 300);
    const auto [before, yellowBefore] = pointsShowing(everythingDrawn(view), view, cloud, inner, 3, isHighlighted);
    QVERIFY(before > 50);
    QVERIFY2(yellowBefore < before / 10, qPrintable(QString("%1 of %2 yellow before").arg(yellowBefore).arg(before)));
    const std::vector<std::uint32_t> selected = s.points;
    const std::size_t selectedCount = selected.size();
    doc.select(std::move(s), selection::CombineMode::Replace);
    const auto check = [&](const char* when) {
      const auto [onScreen, yellow] = pointsShowing(everythingDrawn(view), view, cloud, inner, 3, isHighlighted);
      return onScreen > 50 && yellow >= onScreen * 9 / 10
                 ? QString()
                 : QString("%1: %2 of %3 highlighted").arg(when).arg(yellow).arg(onScreen);
    };
    QString problem = check("16 bits");
    QVERIFY2(problem.isEmpty(), qPrintable(problem));

    // 32 767 empty groups in one step: the next id is past 15 bits.
    std::vector<annotation::NewGroup> many(gui::Membership::kNarrowGroups);
    QVERIFY(doc.annotation().createGroups(many, "many groups").ok());
    QVERIFY(!gui::Membership::fitsNarrow(doc.annotation().nextGroupId()));
    problem = check("32 bits");
    QVERIFY2(problem.isEmpty(), qPrintable(problem));
    // The selection into a group of its own (its id past 0x7FFF), magenta: there with the cloud hidden.
    auto* add = w->groupsPanel().findChild<QPushButton*>("addGroup");
    QVERIFY(add);
    QTest::mouseClick(add, Qt::LeftButton);
    QVERIFY(doc.selection().empty());
    const std::uint32_t id = doc.annotation().pointGroups()[selected.front()];
    QCOMPARE(doc.annotation().pointsOf(id).size(), selectedCount);
    QVERIFY(id >= gui::Membership::kNarrowGroups && id != core::kNoGroup);
    const std::uint32_t ids[1] = {id};
    QVERIFY(doc.annotation().setColour(ids, kMagenta).ok());
    QTest::keyClick(w.get(), Qt::Key_H);
    QVERIFY(w->action("hideCloud")->isChecked());
    const auto [onScreen, magenta] = pointsShowing(everythingDrawn(view), view, cloud, selected, 3, isMagenta);
    QVERIFY2(onScreen > 50 && magenta >= onScreen * 95 / 100,
             qPrintable(QString("%1 of %2 magenta").arg(magenta).arg(onScreen)));
  }

  // Issue 15's first tools, with real mouse events: a rectangle dragged on the 3D view, with
  // Shift and Alt; a click on a point; a click on a panorama's pixel, valid and invalid; Ctrl
  // moving the camera instead. Checked against the selection module called with the same camera
  // (the mouse's coordinates reach it unchanged) and against projecting the points (brute force).
  void theRectangleAndPointToolsSelectWhatTheMouseMarks() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::PointCloud& cloud = doc.dataset().cloud;
    gui::PointView& view = w->pointView();
    view.fitView();  // by hand: the camera stays as it is
    QVERIFY(!everythingDrawn(view).isNull());
    QTest::keyClick(w.get(), Qt::Key_R);
    QVERIFY(w->action("toolRectangle")->isChecked());
    QCOMPARE(w->session().tool(), gui::SelectionTool::Rectangle);
    QVERIFY(w->findChild<QLabel*>("toolHint")->text().contains("Rectangle"));
    const auto tree = doc.indexes().octree();
    const auto drag = [&](QRect r, Qt::KeyboardModifiers keys) {
      QTest::mousePress(&view, Qt::LeftButton, keys, r.topLeft());
      QTest::mouseMove(&view, r.center());
      QTest::mouseMove(&view, r.bottomRight());
      QTest::mouseRelease(&view, Qt::LeftButton, keys, r.bottomRight());
    };
    const auto direct = [&](QRect r) {
      selection::ScreenOptions o;
      o.pointSizePx = view.settings().pointSizePx;
      o.visibleOnly = false;
      o.cutAboveZ = view.cutAboveZ();
      auto s = selection::selectRectangle(view.camera(), cloud, *tree, r.left(), r.top(), r.right() + 1.0, r.bottom() + 1.0, o);
      return s ? s.value().ids : std::vector<std::uint32_t>{};
    };
    const QRect first(view.width() / 4, view.height() / 3, view.width() / 4, view.height() / 5);
    const QRect second = first.translated(first.width() / 2, first.height() / 2);
    drag(first, {});
    const std::vector<std::uint32_t> a = direct(first), b = direct(second);
    QVERIFY(a.size() > 200 && b.size() > 200);
    QCOMPARE(doc.selection().points, a);
    // What a person sees: inside the rectangle (but for its edge pixels) every drawn pixel is
    // highlighted.
    {
      const auto [drawn, yellow] = highlightedInside(view, first.adjusted(2, 2, -2, -2));
      QVERIFY2(drawn > 1000 && yellow >= drawn * 98 / 100, qPrintable(QString("%1 of %2 highlighted").arg(yellow).arg(drawn)));
    }
    const selection::Projector projector(view.camera(), cloud);
    for (std::uint32_t p : a) {
      const auto sp = projector.project(cloud.positions[p]);
      QVERIFY(sp && sp->x >= first.left() && sp->x <= first.right() + 1 && sp->y >= first.top() && sp->y <= first.bottom() + 1);
    }
    drag(second, Qt::ShiftModifier);  // adds
    QCOMPARE(doc.selection().points, selection::combine(a, b, selection::CombineMode::Add));
    drag(first, Qt::AltModifier);     // takes the first away
    QCOMPARE(doc.selection().points, selection::combine(selection::combine(a, b, selection::CombineMode::Add), a,
                                                        selection::CombineMode::Subtract));
    // With Ctrl the camera turns and the selection stays.
    const std::vector<std::uint32_t> before = doc.selection().points;
    const Eigen::Matrix4d viewBefore = view.camera().view;
    drag(first, Qt::ControlModifier);
    QVERIFY(!view.camera().view.isApprox(viewBefore));
    QCOMPARE(doc.selection().points, before);

    // The thesis's frustum: after a rectangle, the depth slider narrows it from its nearest point
    // towards its farthest; Reset drops it and leaves the selection.
    QVERIFY(!everythingDrawn(view).isNull());
    drag(first, {});
    auto* depth = w->findChild<QSlider*>("frustumDepth");
    QVERIFY(depth && depth->isEnabled());
    selection::ScreenOptions through;
    through.pointSizePx = view.settings().pointSizePx;
    through.visibleOnly = false;
    through.cutAboveZ = view.cutAboveZ();
    auto whole = selection::selectRectangle(view.camera(), cloud, *tree, first.left(), first.top(), first.right() + 1.0,
                                            first.bottom() + 1.0, through);
    QVERIFY(whole && whole.value().ids.size() > 200);
    QCOMPARE(doc.selection().points, whole.value().ids);
    const double nearM = whole.value().nearestDepth, farM = whole.value().farthestDepth;
    depth->setValue(500);
    through.depthRange = std::pair{nearM, nearM + (farM - nearM) * 0.5};
    auto half = selection::selectRectangle(view.camera(), cloud, *tree, first.left(), first.top(), first.right() + 1.0,
                                           first.bottom() + 1.0, through);
    QVERIFY(half && !half.value().ids.empty() && half.value().ids.size() < whole.value().ids.size());
    QCOMPARE(doc.selection().points, half.value().ids);
    shoot(*w, "frustum.png");
    depth->setValue(1000);
    QCOMPARE(doc.selection().points, whole.value().ids);
    depth->setValue(300);
    QTest::mouseClick(w->findChild<QToolButton*>("frustumReset"), Qt::LeftButton);
    QVERIFY(!depth->isEnabled());
    QVERIFY(doc.selection().points.size() < whole.value().ids.size());  // the narrowed one stays

    // Point: a click on a point on screen selects the point under it.
    QTest::keyClick(w.get(), Qt::Key_P);
    QCOMPARE(w->session().tool(), gui::SelectionTool::Point);
    QVERIFY(!everythingDrawn(view).isNull());
    const QPoint at(view.width() / 2, view.height() / 2);
    const auto picked = selection::pickPoint(view.camera(), cloud, *tree, at.x() + 0.5, at.y() + 0.5, 4, view.drawnOptions());
    QVERIFY(picked && picked.value());
    QTest::mouseClick(&view, Qt::LeftButton, {}, at);
    QCOMPARE(doc.selection().points, std::vector<std::uint32_t>{*picked.value()});
    const auto sp = selection::Projector(view.camera(), cloud).project(cloud.positions[*picked.value()]);
    QVERIFY(sp && std::abs(sp->x - (at.x() + 0.5)) <= 4 && std::abs(sp->y - (at.y() + 0.5)) <= 4);

    // A panorama's pixel: a valid one selects its point, an invalid one the pixel itself.
    w->panoramaTabs().setCurrentIndex(0);
    gui::PanoramaView* pano = w->panorama(0);
    QVERIFY(QTest::qWaitForWindowExposed(pano));
    const core::PanoramicMap& map = doc.dataset().maps[0];
    const auto clickPixel = [&](std::uint32_t pixel, Qt::KeyboardModifiers keys) {
      const QPoint p = pano->widgetPositionOf(pixel).toPoint();
      const std::optional<std::uint32_t> under = pano->mapPixelAt(p);
      QTest::mouseClick(pano, Qt::LeftButton, keys, p);
      return under;
    };
    const auto valid = clickPixel(map.cols * (map.rows / 2) + map.cols / 3, {});
    QVERIFY(valid && map.pointIndex[*valid] >= 0);
    QCOMPARE(doc.selection().points, std::vector<std::uint32_t>{static_cast<std::uint32_t>(map.pointIndex[*valid])});
    QVERIFY(doc.selection().pixels.empty());
    // An invalid pixel that is the one under its own centre on screen (the picture is shrunk to
    // fit: the pixel under a position is the one the view maps it to).
    std::optional<std::uint32_t> invalid;
    for (std::uint32_t px = 0; px < map.pixelCount() && !invalid; ++px) {
      if (map.pointIndex[px] >= 0) continue;
      const auto under = pano->mapPixelAt(pano->widgetPositionOf(px).toPoint());
      if (under && map.pointIndex[*under] < 0) invalid = under;
    }
    QVERIFY(invalid);
    QCOMPARE(clickPixel(*invalid, Qt::ShiftModifier), invalid);  // added to the point
    QCOMPARE(doc.selection().pixels, (std::vector<core::InvalidPixelRef>{{0, *invalid}}));
    QCOMPARE(doc.selection().points.size(), std::size_t{1});
    // The navigating tool (N): a click selects nothing.
    QTest::keyClick(w.get(), Qt::Key_N);
    QCOMPARE(w->session().tool(), gui::SelectionTool::Camera);
    const document::TemporarySelection kept = doc.selection();
    QTest::mouseClick(&view, Qt::LeftButton, {}, at);
    QCOMPARE(doc.selection(), kept);
  }

  void labelKeysMakeInstancesLabelCheckedGroupsAndEnterAndDeleteWorkInTheViews() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::PointCloud& cloud = doc.dataset().cloud;
    const auto& groups = doc.annotation().groups();
    const auto selectPatch = [&](std::uint32_t row0, std::uint32_t col0) {
      document::TemporarySelection s;
      s.points = patchOfScan0(cloud, row0, row0 + 10, col0, col0 + 10);
      doc.select(s, selection::CombineMode::Replace);
      return s.points;
    };
    w->groupsPanel().setKnownLabels({"chair", "table"});  // as File > Load a label list does
    const QLabel* shown = w->groupsPanel().findChild<QLabel*>("labelKeys");
    QVERIFY(shown && shown->isVisible());
    QVERIFY2(shown->text().contains("<b>1</b>&nbsp;chair") && shown->text().contains("<b>2</b>&nbsp;table"),
             qPrintable(shown->text()));

    // 1: a new chair; 1 again: another; Alt+1: into the last one.
    const std::vector<std::uint32_t> a = selectPatch(70, 20);
    QVERIFY(!a.empty());
    QTest::keyClick(w.get(), Qt::Key_1);
    QCOMPARE(groups.size(), std::size_t{1});
    QCOMPARE(groups.begin()->second.attributes.label, std::string("chair"));
    QCOMPARE(groups.begin()->second.attributes.name, std::string("chair 1"));
    QCOMPARE(groups.begin()->second.pointCount, a.size());
    QVERIFY(doc.selection().empty());
    const std::vector<std::uint32_t> b = selectPatch(70, 40), c = selectPatch(70, 60);
    selectPatch(70, 40);
    QTest::keyClick(w.get(), Qt::Key_1);
    selectPatch(70, 60);
    QTest::keyClick(w.get(), Qt::Key_1, Qt::AltModifier);
    QCOMPARE(groups.size(), std::size_t{2});
    const annotation::Group& second = std::next(groups.begin())->second;
    QCOMPARE(second.attributes.name, std::string("chair 2"));
    QCOMPARE(second.pointCount, b.size() + c.size());

    // The keypad's 1 is the front view, not a label.
    const Eigen::Matrix4d before = w->pointView().camera().view;
    selectPatch(70, 80);
    QTest::keyClick(w.get(), Qt::Key_1, Qt::KeypadModifier);
    QCOMPARE(groups.size(), std::size_t{2});
    QVERIFY(!w->pointView().camera().view.isApprox(before));

    // Enter in the 3D view: a new group without a label; Delete: out of every group.
    w->pointView().widget()->setFocus();
    QVERIFY(QTest::qWaitFor([&] { return w->pointView().widget()->hasFocus(); }));
    QTest::keyClick(w->pointView().widget(), Qt::Key_Return);
    QCOMPARE(groups.size(), std::size_t{3});
    QVERIFY(groups.rbegin()->second.attributes.label.empty());
    selectPatch(70, 20);
    QTest::keyClick(w->pointView().widget(), Qt::Key_Delete);
    QCOMPARE(groups.begin()->second.pointCount, std::size_t{0});

    // Nothing selected: the key labels the checked groups (one step).
    QVERIFY(doc.selection().empty());
    const std::uint32_t checked[2] = {groups.begin()->first, std::next(groups.begin())->first};
    QVERIFY(doc.annotation().setSelected(checked, true).ok());
    const std::size_t steps = doc.annotation().undoSteps().size();
    QTest::keyClick(w.get(), Qt::Key_2);
    QCOMPARE(groups.at(checked[0]).attributes.label, std::string("table"));
    QCOMPARE(groups.at(checked[1]).attributes.label, std::string("table"));
    QCOMPARE(doc.annotation().undoSteps().size(), steps + 1);

    // A label typed on a group gets the next key, shown; typing a digit in the filter labels nothing.
    gui::GroupListModel& model = w->groupsPanel().model();
    QVERIFY(model.setData(model.index(model.rowOf(groups.rbegin()->first), gui::GroupListModel::Label), "sofa", Qt::EditRole));
    QVERIFY2(shown->text().contains("<b>3</b>&nbsp;sofa"), qPrintable(shown->text()));
    QLineEdit* filter = w->groupsPanel().findChild<QLineEdit*>();
    QVERIFY(filter);
    selectPatch(70, 100);
    filter->setFocus();
    QTest::keyClick(filter, Qt::Key_3);
    QCOMPARE(filter->text(), QString("3"));
    QCOMPARE(groups.size(), std::size_t{3});
    QTest::keyClick(w.get(), Qt::Key_3);
    QCOMPARE(groups.rbegin()->second.attributes.name, std::string("sofa 2"));
    shoot(*w, "label-keys.png");
    // Undo takes the last group away again, as any step.
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(groups.size(), std::size_t{3});
  }

  // Region growing as the thesis has it: press on a panorama's pixel, drag away, the threshold
  // follows the distance from the seed over the map's diagonal, the region at every step (the
  // selection module's one-shot growth at that threshold), shown in the panorama and in 3D; back
  // towards the seed it shrinks; Shift adds it to what was selected.
  void regionGrowingFollowsTheDragInThePanoramaAndShowsIn3D() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::Dataset& d = doc.dataset();
    QTest::keyClick(w.get(), Qt::Key_G);
    QCOMPARE(w->session().tool(), gui::SelectionTool::GrowColour);
    QVERIFY(w->findChild<QLabel*>("toolHint")->text().contains("Region growing by colour"));
    w->panoramaTabs().setCurrentIndex(0);
    gui::PanoramaView* pano = w->panorama(0);
    QVERIFY(QTest::qWaitForWindowExposed(pano));
    const core::PanoramicMap& map = d.maps[0];
    // A floor pixel, with room around it on screen to drag.
    float floor = 1e30f;
    for (const core::Vec3f& p : d.cloud.positions) floor = std::min(floor, p.z);
    std::optional<std::uint32_t> seed;
    for (std::uint32_t px = 0; px < map.pixelCount() && !seed; px += 7) {
      const std::int32_t point = map.pointIndex[px];
      const QPointF at = pano->widgetPositionOf(px);
      if (point >= 0 && d.cloud.positions[static_cast<std::size_t>(point)].z < floor + 0.02f && at.x() > 60 &&
          at.x() < pano->width() - 60 && pano->mapPixelAt(at) == px) {
        seed = px;
      }
    }
    QVERIFY(seed);
    const QPoint at = pano->widgetPositionOf(*seed).toPoint();
    const double diagonal = std::hypot(double(map.cols), double(map.rows));
    const auto expected = [&](double widgetDistance) {
      const double threshold = selection::thresholdForDrag(widgetDistance / pano->scale(), diagonal, 0, 255 * std::sqrt(3.0));
      auto g = selection::RegionGrowth::grow(d, 0, *seed / map.cols, *seed % map.cols, selection::Similarity::Colour);
      return g ? g.value().at(threshold) : selection::PixelSelection{};
    };
    QTest::mousePress(pano, Qt::LeftButton, {}, at);
    QCOMPARE(doc.selection().points, expected(0).points);
    std::size_t largest = 0;
    for (const int dx : {4, 10, 20, 10}) {  // out, then back towards the seed
      QTest::mouseMove(pano, at + QPoint(dx, 0));
      const selection::PixelSelection e = expected(std::hypot(double(dx), 0.0));
      QCOMPARE(doc.selection().points, e.points);
      largest = std::max(largest, e.points.size());
    }
    QTest::mouseRelease(pano, Qt::LeftButton, {}, at + QPoint(10, 0));
    QVERIFY2(largest > 300, qPrintable(QString("the largest region: %1 points").arg(largest)));
    QVERIFY(doc.selection().points.size() < largest);
    const std::vector<std::uint32_t> region = doc.selection().points;
    // In the panorama: the seed's pixel in the selection's colour.
    const auto [px, py] = pano->picture().pictureOf(*seed);
    QVERIFY(isHighlighted(pano->picture().pixels()[static_cast<std::size_t>(py) * pano->picture().width() + px]));
    // In 3D: most of the region's points on screen are highlighted (furniture hides a few).
    gui::PointView& view = w->pointView();
    view.fitView();
    const auto [onScreen, yellow] = pointsShowing(everythingDrawn(view), view, d.cloud, region, 1, isHighlighted);
    QVERIFY2(onScreen > 50 && yellow >= onScreen * 7 / 10, qPrintable(QString("%1 of %2 highlighted").arg(yellow).arg(onScreen)));
    shoot(*w, "region-growing.png");
    // With Shift a second region is added to the first.
    const QPoint other = pano->widgetPositionOf(map.cols * (map.rows / 4) + map.cols / 4).toPoint();
    const auto seed2 = pano->mapPixelAt(other);
    QVERIFY(seed2);
    QTest::mousePress(pano, Qt::LeftButton, Qt::ShiftModifier, other);
    auto g2 = selection::RegionGrowth::grow(d, 0, *seed2 / map.cols, *seed2 % map.cols, selection::Similarity::Colour);
    QVERIFY(g2);
    QTest::mouseRelease(pano, Qt::LeftButton, Qt::ShiftModifier, other);
    QCOMPARE(doc.selection().points, selection::combine(region, g2.value().at(0).points, selection::CombineMode::Add));
  }

  // The lasso (free-hand, and by clicked corners) and the brush, with real mouse events: what
  // shows only, as OpenGL draws it (every drawn pixel inside the lasso highlighted), or every
  // depth with Through; checked against the selection module with the same camera.
  void theLassoAndBrushSelectWhatShowsUnderThemOrEveryDepthThrough() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::PointCloud& cloud = doc.dataset().cloud;
    gui::PointView& view = w->pointView();
    view.fitView();
    QVERIFY(!everythingDrawn(view).isNull());
    const auto tree = doc.indexes().octree();
    QTest::keyClick(w.get(), Qt::Key_O);
    QCOMPARE(w->session().tool(), gui::SelectionTool::Lasso);
    QVERIFY(!w->action("selectThrough")->isChecked());
    const QRect box(view.width() / 4, view.height() / 3, view.width() / 3, view.height() / 4);
    const std::vector<QPoint> corners{box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
    std::vector<Eigen::Vector2d> polygon;
    for (const QPoint& c : corners) polygon.emplace_back(c.x(), c.y());
    const auto expectedLasso = [&](bool visibleOnly) {
      selection::ScreenOptions o;
      o.pointSizePx = view.settings().pointSizePx;
      o.visibleOnly = visibleOnly;
      o.cutAboveZ = view.cutAboveZ();  // the ceiling cut away is neither drawn nor selected
      auto s = selection::selectLasso(view.camera(), cloud, *tree, polygon, o);
      return s ? s.value().ids : std::vector<std::uint32_t>{};
    };
    // Free-hand: dragged along the four corners.
    QTest::mousePress(&view, Qt::LeftButton, {}, corners[0]);
    for (std::size_t k = 1; k < corners.size(); ++k) QTest::mouseMove(&view, corners[k]);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, corners.back());
    const std::vector<std::uint32_t> visible = expectedLasso(true);
    QVERIFY(visible.size() > 300);
    QCOMPARE(doc.selection().points, visible);
    {
      // What a person sees: every drawn pixel inside (but for the edges) is highlighted.
      const auto [drawn, yellow] = highlightedInside(view, box.adjusted(3, 3, -3, -3));
      QVERIFY2(drawn > 1000 && yellow >= drawn * 98 / 100, qPrintable(QString("%1 of %2 highlighted").arg(yellow).arg(drawn)));
    }
    // By clicks: the corners, the last one double-clicked, the same polygon.
    doc.clearSelection();
    for (std::size_t k = 0; k + 1 < corners.size(); ++k) QTest::mouseClick(&view, Qt::LeftButton, {}, corners[k]);
    QVERIFY(doc.selection().points != visible);  // three corners make a triangle, not the box
    QTest::mouseDClick(&view, Qt::LeftButton, {}, corners.back());
    QCOMPARE(doc.selection().points, visible);
    shoot(*w, "lasso.png");
    // Through (T): every depth, hidden points too.
    QTest::keyClick(w.get(), Qt::Key_T);
    QVERIFY(w->action("selectThrough")->isChecked());
    QTest::mousePress(&view, Qt::LeftButton, {}, corners[0]);
    for (std::size_t k = 1; k < corners.size(); ++k) QTest::mouseMove(&view, corners[k]);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, corners.back());
    const std::vector<std::uint32_t> through = expectedLasso(false);
    QCOMPARE(doc.selection().points, through);
    QVERIFY2(through.size() > visible.size() + visible.size() / 20,
             qPrintable(QString("%1 through, %2 visible").arg(through.size()).arg(visible.size())));
    QCOMPARE(selection::combine(visible, through, selection::CombineMode::Subtract), std::vector<std::uint32_t>{});
    QTest::keyClick(w.get(), Qt::Key_T);

    // The brush: a stroke, added with Shift to an empty selection, then again taken away with Alt.
    doc.clearSelection();
    QTest::keyClick(w.get(), Qt::Key_B);
    QCOMPARE(w->session().tool(), gui::SelectionTool::Brush);
    const std::vector<QPoint> stroke{box.topLeft(), box.center(), box.bottomRight()};
    std::vector<Eigen::Vector2d> path;
    for (const QPoint& p : stroke) path.emplace_back(p.x(), p.y());
    const auto paint = [&](Qt::KeyboardModifiers keys, const char* shot) {
      QTest::mousePress(&view, Qt::LeftButton, keys, stroke[0]);
      for (std::size_t k = 1; k < stroke.size(); ++k) QTest::mouseMove(&view, stroke[k]);
      if (shot) shoot(*w, shot);  // the stroke and the brush's circle drawn over the view
      QTest::mouseRelease(&view, Qt::LeftButton, keys, stroke.back());
    };
    paint(Qt::ShiftModifier, "brush.png");
    selection::ScreenOptions o;
    o.pointSizePx = view.settings().pointSizePx;
    o.cutAboveZ = view.cutAboveZ();
    auto brushed = selection::selectBrush(view.camera(), cloud, *tree, path, view.brushRadius(), o);
    QVERIFY(brushed && brushed.value().ids.size() > 100);
    QCOMPARE(doc.selection().points, brushed.value().ids);
    paint(Qt::AltModifier, nullptr);
    QVERIFY(doc.selection().empty());

    // With the cloud hidden (H: groups only), what is not drawn is not selected: the lasso takes
    // only the points of the group shown, however deep it reaches (Through).
    document::TemporarySelection half;
    half.points.assign(visible.begin(), visible.begin() + static_cast<std::ptrdiff_t>(visible.size() / 2));
    doc.select(half, selection::CombineMode::Replace);
    QTest::keyClick(w.get(), Qt::Key_G, Qt::ControlModifier);
    QVERIFY(doc.selection().empty());
    QTest::keyClick(w.get(), Qt::Key_H);
    QVERIFY(w->action("hideCloud")->isChecked());
    QTest::keyClick(w.get(), Qt::Key_O);
    QTest::keyClick(w.get(), Qt::Key_T);
    QTest::mousePress(&view, Qt::LeftButton, {}, corners[0]);
    for (std::size_t k = 1; k < corners.size(); ++k) QTest::mouseMove(&view, corners[k]);
    QTest::mouseRelease(&view, Qt::LeftButton, {}, corners.back());
    QCOMPARE(doc.selection().points, half.points);
  }

  // One click on the table top in a panorama (its smooth surface), then completed across scans
  // (C); one click on a chair in 3D (the whole object): each against the simulator's truth.
  void oneClickAndCompletionSelectTheObjectsTheTruthHas() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::Dataset& d = doc.dataset();
    const std::vector<std::uint32_t> truth = trueSurfaces(d);
    const auto& surfaces = m_scene.surfaces();
    const auto surfaceOf = [&](std::uint32_t instance) -> const simulation::SceneSurface* {
      return instance >= 1 && instance <= surfaces.size() ? &surfaces[instance - 1] : nullptr;
    };
    // The table top: the table's surface with the most points, seen from scan 0.
    std::map<std::uint32_t, std::size_t> tableSizes;
    for (std::uint32_t t : truth) {
      if (const auto* s = surfaceOf(t); s && s->className == "table") ++tableSizes[t];
    }
    QVERIFY(!tableSizes.empty());
    const std::uint32_t top = std::max_element(tableSizes.begin(), tableSizes.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
    QTest::keyClick(w.get(), Qt::Key_J);
    QCOMPARE(w->session().tool(), gui::SelectionTool::SmoothSurface);
    w->panoramaTabs().setCurrentIndex(0);
    gui::PanoramaView* pano = w->panorama(0);
    QVERIFY(QTest::qWaitForWindowExposed(pano));
    const core::PanoramicMap& map = d.maps[0];
    std::optional<std::uint32_t> seed;
    for (std::uint32_t px = 0; px < map.pixelCount() && !seed; ++px) {
      const std::int32_t point = map.pointIndex[px];
      if (point >= 0 && truth[static_cast<std::size_t>(point)] == top && pano->mapPixelAt(pano->widgetPositionOf(px)) == px) seed = px;
    }
    QVERIFY(seed);
    QTest::mouseClick(pano, Qt::LeftButton, {}, pano->widgetPositionOf(*seed).toPoint());
    w->tasks().wait();
    const auto isTop = [&](std::uint32_t t) { return t == top; };
    const double clicked = iou(doc.selection().points, truth, isTop);
    qInfo("table top: one click IoU %.3f (%zu points)", clicked, doc.selection().points.size());
    QVERIFY2(clicked >= 0.9, qPrintable(QString("IoU %1").arg(clicked)));
    // Scan 0's part of the top (what a region grown on its panorama holds), completed across
    // scans (C) to the others' parts.
    document::TemporarySelection scan0;
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      if (truth[p] == top && d.cloud.scanIndex[p] == 0) scan0.points.push_back(p);
    }
    doc.select(scan0, selection::CombineMode::Replace);
    const double partial = iou(doc.selection().points, truth, isTop);
    QTest::keyClick(w.get(), Qt::Key_C);
    w->tasks().wait();
    const double completed = iou(doc.selection().points, truth, isTop);
    std::size_t added = 0, addedOnTop = 0;
    for (std::uint32_t p : doc.selection().points) {
      if (d.cloud.scanIndex[p] == 0) continue;
      ++added;
      addedOnTop += truth[p] == top;
    }
    qInfo("table top from scan 0: IoU %.3f, completed across scans %.3f (%zu points added, %zu on the top)", partial,
          completed, added, addedOnTop);
    // On this coarse room (a scan of 120 x 240 pixels: points 5-8 cm apart on the top) the
    // completion looks twice the spacing far (0.937 when written; 0.754 with a fixed 2 cm); what it
    // adds is the top's but for a few rim points (111 of 120).
    QVERIFY2(added > 20 && addedOnTop * 10 >= added * 9 && completed > partial + 0.05,
             qPrintable(QString("IoU %1 then %2").arg(partial).arg(completed)));

    // A chair, whole, by one click on a point of it in 3D.
    QTest::keyClick(w.get(), Qt::Key_J, Qt::ShiftModifier);
    QCOMPARE(w->session().tool(), gui::SelectionTool::WholeObject);
    gui::PointView& view = w->pointView();
    view.fitView();
    QVERIFY(!everythingDrawn(view).isNull());
    const auto tree = doc.indexes().octree();
    std::optional<QPoint> onChair;
    std::string chairName;
    for (int y = view.height() / 8; y < view.height() * 7 / 8 && !onChair; y += 3) {
      for (int x = view.width() / 8; x < view.width() * 7 / 8 && !onChair; x += 3) {
        const auto p = selection::pickPoint(view.camera(), d.cloud, *tree, x + 0.5, y + 0.5, 4, view.drawnOptions());
        const auto* s = p && p.value() ? surfaceOf(truth[*p.value()]) : nullptr;
        if (s && s->className == "chair") onChair = QPoint(x, y), chairName = s->objectName;
      }
    }
    QVERIFY(onChair);
    QTest::mouseClick(&view, Qt::LeftButton, {}, *onChair);
    w->tasks().wait();
    const double chair = iou(doc.selection().points, truth, [&](std::uint32_t t) {
      const auto* s = surfaceOf(t);
      return s && s->objectName == chairName;
    });
    qInfo("%s: one click IoU %.3f (%zu points)", chairName.c_str(), chair, doc.selection().points.size());
    QVERIFY2(chair >= 0.8, qPrintable(QString("%1: IoU %2").arg(QString::fromStdString(chairName)).arg(chair)));
    shoot(*w, "one-click.png");
  }

  // The thesis's sphere: placed by a click on a point, its radius by Shift and the wheel, moved
  // across the view by Alt+Ctrl and a drag, along it by Alt+D and the wheel; the selection at each
  // step the points inside (brute force over the cloud, those the view draws).
  void theSphereIsPlacedResizedAndMovedAsTheThesisHasIt() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::PointCloud& cloud = doc.dataset().cloud;
    gui::PointView& view = w->pointView();
    view.fitView();
    QVERIFY(!everythingDrawn(view).isNull());
    QTest::keyClick(w.get(), Qt::Key_X);
    QCOMPARE(w->session().tool(), gui::SelectionTool::Sphere);
    auto* radius = w->findChild<QDoubleSpinBox*>("sphereRadius");
    QVERIFY(radius);
    radius->setValue(0.4);
    const auto inside = [&](const Eigen::Vector3d& centre, double r) {
      std::vector<std::uint32_t> ids;
      for (std::uint32_t p = 0; p < cloud.pointCount(); ++p) {
        const core::Vec3f& v = cloud.positions[p];
        if (v.z > view.cutAboveZ()) continue;
        if ((cloud.origin + Eigen::Vector3d(v.x, v.y, v.z) - centre).norm() <= r) ids.push_back(p);
      }
      return ids;
    };
    const QPoint at(view.width() / 2, view.height() / 2);
    const auto tree = doc.indexes().octree();
    const auto picked = selection::pickPoint(view.camera(), cloud, *tree, at.x() + 0.5, at.y() + 0.5, 4, view.drawnOptions());
    QVERIFY(picked && picked.value());
    const core::Vec3f& p = cloud.positions[*picked.value()];
    Eigen::Vector3d centre = cloud.origin + Eigen::Vector3d(p.x, p.y, p.z);
    QTest::mouseClick(&view, Qt::LeftButton, {}, at);
    QCOMPARE(doc.selection().points, inside(centre, 0.4));
    QVERIFY(doc.selection().points.size() > 50);
    const auto wheel = [&](Qt::KeyboardModifiers keys, int delta) {
      QWheelEvent e(QPointF(at), view.mapToGlobal(QPointF(at)), QPoint(), QPoint(0, delta), Qt::NoButton, keys,
                    Qt::NoScrollPhase, false);
      QCoreApplication::sendEvent(&view, &e);
    };
    // Shift and two notches up: 1.1 squared the radius.
    wheel(Qt::ShiftModifier, 240);
    QVERIFY(std::abs(radius->value() - 0.484) < 0.006);
    QCOMPARE(doc.selection().points, inside(centre, radius->value()));
    // Alt+Ctrl and a drag: across the view, the cursor's way.
    const selection::Camera camera = view.camera();
    QTest::mousePress(&view, Qt::LeftButton, Qt::AltModifier | Qt::ControlModifier, at);
    QTest::mouseMove(&view, at + QPoint(30, 0));
    QTest::mouseRelease(&view, Qt::LeftButton, Qt::AltModifier | Qt::ControlModifier, at + QPoint(30, 0));
    QVERIFY(view.camera().view.isApprox(camera.view));  // the camera stayed
    centre = selection::moveInViewPlane(camera, centre, 30, 0);
    QCOMPARE(doc.selection().points, inside(centre, radius->value()));
    shoot(*w, "sphere.png");
    // Alt+D and one notch forward: nearer by a quarter of the radius.
    QTest::keyPress(&view, Qt::Key_D);
    wheel(Qt::AltModifier, 120);
    QTest::keyRelease(&view, Qt::Key_D);
    centre = selection::moveAlongView(camera, centre, -radius->value() / 4);
    QCOMPARE(doc.selection().points, inside(centre, radius->value()));
    QVERIFY(view.camera().view.isApprox(camera.view));
    // Another tool: the sphere goes, its selection stays.
    const std::vector<std::uint32_t> kept = doc.selection().points;
    QTest::keyClick(w.get(), Qt::Key_N);
    QCOMPARE(doc.selection().points, kept);
  }

  // The segmentation panel on the column: its points as a checked group, fitted (Ctrl+F) on a
  // worker, the cylinder recommended with the column's true radius, its error shown on the ramp,
  // its inliers visualised, accepted as a group carrying the cylinder (one undo step).
  void theSegmentationPanelFitsTheColumnAndAcceptsItsCylinder() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::Dataset& d = doc.dataset();
    const std::vector<std::uint32_t> truth = trueSurfaces(d);
    const auto& surfaces = m_scene.surfaces();
    document::TemporarySelection column;
    std::uint32_t columnSurface = 0;
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      const std::uint32_t t = truth[p];
      if (t >= 1 && t <= surfaces.size() && surfaces[t - 1].className == "column" &&
          std::holds_alternative<simulation::CylinderSurface>(surfaces[t - 1].shape)) {
        column.points.push_back(p);
        columnSurface = t;
      }
    }
    QVERIFY(column.points.size() > 100);
    // Fitting with nothing checked says so.
    bool told = false;
    whenOpen<QMessageBox>([&](QMessageBox& box) {
      told = box.informativeText().contains("No group is checked");
      box.accept();
    });
    QTest::keyClick(w.get(), Qt::Key_F, Qt::ControlModifier);
    QVERIFY(told);
    w->activateWindow();  // back from the dialog: window shortcuts need the active window
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    doc.select(column, selection::CombineMode::Replace);
    QTest::keyClick(w.get(), Qt::Key_G, Qt::ControlModifier);
    QCOMPARE(doc.annotation().groups().size(), std::size_t{1});
    const std::uint32_t group = doc.annotation().groups().begin()->first;
    const std::uint32_t ids[1] = {group};
    QVERIFY(doc.annotation().setSelected(ids, true).ok());
    QTest::keyClick(w.get(), Qt::Key_F, Qt::ControlModifier);
    w->tasks().wait();
    gui::SegmentationPanel& panel = w->segmentationPanel();
    QVERIFY(panel.isVisible());
    const auto& report = panel.report();
    QVERIFY(report);
    QVERIFY(report->recommended == core::PrimitiveType::Cylinder);
    const segmentation::ShapeFit* cylinder = report->fit(core::PrimitiveType::Cylinder);
    QVERIFY(cylinder && cylinder->found && cylinder->coverage > 0.9);
    const auto& trueShape = std::get<simulation::CylinderSurface>(surfaces[columnSurface - 1].shape);
    QVERIFY2(std::abs(cylinder->primitive.parameters[6] - trueShape.radius) < 0.01,
             qPrintable(QString("radius %1, true %2").arg(cylinder->primitive.parameters[6]).arg(trueShape.radius)));
    auto* table = panel.findChild<QTableWidget*>("fitTable");
    QVERIFY(table && table->item(2, 0)->text().contains("recommended"));
    QVERIFY(table->item(2, 0)->toolTip().contains("radius"));
    const auto button = [&](int row, int col) { return panel.findChild<QPushButton*>(QString("fit%1_%2").arg(row).arg(col)); };
    // Visualise: the inliers selected.
    QTest::mouseClick(button(2, 3), Qt::LeftButton);
    QCOMPARE(doc.selection().points, cylinder->inliers);
    doc.clearSelection();
    // Show error: the column's points on the ramp (blue near the surface), not in its group's colour.
    gui::PointView& view = w->pointView();
    QVERIFY(showTheCeiling(*w));
    view.fitView();
    QTest::mouseClick(button(2, 4), Qt::LeftButton);
    QVERIFY(view.showingValues());
    const core::Rgb8 groupColour = doc.annotation().group(group)->attributes.colour;
    const auto [onScreen, ramped] = pointsShowing(everythingDrawn(view), view, d.cloud, column.points, 1, [&](QRgb c) {
      return qBlue(c) > qRed(c) && !(qRed(c) == groupColour.r && qGreen(c) == groupColour.g && qBlue(c) == groupColour.b);
    });
    QVERIFY2(onScreen > 20 && ramped >= onScreen * 8 / 10, qPrintable(QString("%1 of %2 on the ramp's blue end").arg(ramped).arg(onScreen)));
    shoot(*w, "fit-error.png");
    // Accept: a group of the inliers carrying the cylinder, one step; undone, gone.
    const std::size_t steps = doc.annotation().undoSteps().size();
    QTest::mouseClick(button(2, 5), Qt::LeftButton);
    QCOMPARE(doc.annotation().undoSteps().size(), steps + 1);
    const annotation::Group& accepted = doc.annotation().groups().rbegin()->second;
    QVERIFY(accepted.attributes.primitive && accepted.attributes.primitive->type == core::PrimitiveType::Cylinder);
    QCOMPARE(accepted.pointCount, cylinder->inliers.size());
    QVERIFY(!view.showingValues());
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(doc.annotation().groups().size(), std::size_t{1});
  }

  // Issue 15's whole session, as a person would do it with the mouse and keys, on a finer room
  // (240 x 480 pixels a scan) than the other tests: the table top region-grown on a panorama,
  // completed across scans, topped up by one click, labelled by its key; the column selected by
  // one click, fitted, its error looked at, its cylinder accepted and labelled; two undos and a redo; planes
  // detected and every group locked; a chair framed by a rectangle, its depth narrowed, into a new
  // group; a lasso over the locked table and the chair leaving the table's points where they were;
  // the labels exported as PLY and read back against the simulator's truth: IoU >= 0.95 each.
  void annotatesTheRoomFromStartToEndAsAPersonWould() {
    simulation::ScanSettings settings;
    settings.rows = 240;
    settings.cols = 480;
    auto scans = simulation::simulateScans(m_scene, simulation::furnishedRoomScanners(3, 7), settings);
    QVERIFY(scans.ok());
    const QString room = m_dir.path() + "/fine-room.ptx";
    QVERIFY(io::writePtx(room.toStdString(), scans.value().dataset).ok());
    auto w = openWindow({room});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    const core::Dataset& d = doc.dataset();
    const std::vector<std::uint32_t> truth = trueSurfaces(d, scans.value().pixelInstances);
    const auto& surfaces = m_scene.surfaces();
    const auto surfaceOf = [&](std::uint32_t t) -> const simulation::SceneSurface* {
      return t >= 1 && t <= surfaces.size() ? &surfaces[t - 1] : nullptr;
    };
    const auto& groups = doc.annotation().groups();
    w->groupsPanel().setKnownLabels({"table", "chair", "column"});  // keys 1, 2, 3

    gui::PointView& view = w->pointView();
    view.fitView();
    QVERIFY(!everythingDrawn(view).isNull());
    const auto enterInTheView = [&] {
      w->pointView().widget()->setFocus();
      QVERIFY(QTest::qWaitFor([&] { return w->pointView().widget()->hasFocus(); }));
      QTest::keyClick(w->pointView().widget(), Qt::Key_Return);
    };
    const auto tree = doc.indexes().octree();
    // A pixel of the 3D view whose point (its id) `isIt` accepts.
    const auto onScreen = [&](const std::function<bool(std::uint32_t)>& isIt) -> std::optional<QPoint> {
      for (int y = 0; y < view.height(); y += 2) {
        for (int x = 0; x < view.width(); x += 2) {
          const auto p = selection::pickPoint(view.camera(), d.cloud, *tree, x + 0.5, y + 0.5, 4, view.drawnOptions());
          if (p && p.value() && isIt(*p.value())) return QPoint(x, y);
        }
      }
      return std::nullopt;
    };
    // 1. The table top, grown on the first panorama: the drag let go where the region looked best
    // (the truth plays the person's eye), then completed across scans (C), labelled (1).
    std::map<std::uint32_t, std::size_t> tableSizes;
    for (std::uint32_t t : truth) {
      if (const auto* sf = surfaceOf(t); sf && sf->className == "table") ++tableSizes[t];
    }
    const std::uint32_t top = std::max_element(tableSizes.begin(), tableSizes.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
    // The table top as a person sees it: the slab, its upper face and its edges (a region by
    // colour takes both; the simulator makes them separate surfaces of the table): the table's
    // points from 5 cm below the upper face up. `slab` marks them 1, in the role of a truth.
    float topZ = std::numeric_limits<float>::max();
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      if (truth[p] == top) topZ = std::min(topZ, d.cloud.positions[p].z);
    }
    std::vector<std::uint32_t> slab(truth.size(), 0);
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      const auto* sf = surfaceOf(truth[p]);
      slab[p] = sf && sf->objectName == surfaceOf(top)->objectName && d.cloud.positions[p].z >= topZ - 0.05f;
    }
    const auto isTop = [](std::uint32_t inSlab) { return inSlab == 1; };
    QTest::keyClick(w.get(), Qt::Key_G);
    w->panoramaTabs().setCurrentIndex(0);
    gui::PanoramaView* pano = w->panorama(0);
    QVERIFY(QTest::qWaitForWindowExposed(pano));
    const core::PanoramicMap& map = d.maps[0];
    std::optional<std::uint32_t> seed;
    std::size_t bestAround = 0;
    for (std::uint32_t px = 0; px < map.pixelCount(); ++px) {
      // The top's pixel with the most top pixels about it: well inside, as a person would press.
      const std::int32_t point = map.pointIndex[px];
      if (point < 0 || truth[static_cast<std::size_t>(point)] != top) continue;
      std::size_t around = 0;
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const int r = static_cast<int>(px / map.cols) + dy, c = static_cast<int>(px % map.cols) + dx;
          if (r < 0 || c < 0 || r >= static_cast<int>(map.rows) || c >= static_cast<int>(map.cols)) continue;
          const std::int32_t q = map.pointIndex[static_cast<std::size_t>(r) * map.cols + static_cast<std::size_t>(c)];
          around += q >= 0 && truth[static_cast<std::size_t>(q)] == top;
        }
      }
      if (around > bestAround) bestAround = around, seed = px;
    }
    QVERIFY(seed);
    const QPoint at = pano->widgetPositionOf(*seed).toPoint();
    // Out while the region gets better, a little further to be sure, then back to the best.
    QTest::mousePress(pano, Qt::LeftButton, {}, at);
    int best = 0;
    double bestIoU = iou(doc.selection().points, slab, isTop);
    for (int dx = 1; dx < pano->width() / 2 && dx < best + 25; ++dx) {
      QTest::mouseMove(pano, at + QPoint(dx, 0));
      const double now = iou(doc.selection().points, slab, isTop);
      if (now > bestIoU) bestIoU = now, best = dx;
    }
    QTest::mouseMove(pano, at + QPoint(best, 0));
    QTest::mouseRelease(pano, Qt::LeftButton, {}, at + QPoint(best, 0));
    const double grown = iou(doc.selection().points, slab, isTop);
    QTest::keyClick(w.get(), Qt::Key_C);
    w->tasks().wait();
    const double completed = iou(doc.selection().points, slab, isTop);
    // What the scans' overlap leaves out, added by one click on the top's smooth surface (J, Shift).
    QTest::keyClick(w.get(), Qt::Key_J);
    const std::optional<QPoint> onTop = onScreen([&](std::uint32_t p) { return slab[p] == 1; });
    QVERIFY(onTop);
    QTest::mouseClick(&view, Qt::LeftButton, Qt::ShiftModifier, *onTop);
    w->tasks().wait();
    const double added = iou(doc.selection().points, slab, isTop);
    QTest::keyClick(w.get(), Qt::Key_1);
    QCOMPARE(groups.size(), std::size_t{1});
    const std::uint32_t table = groups.begin()->first;
    QCOMPARE(groups.at(table).attributes.label, std::string("table"));
    qInfo("table top: grown on scan 0 %.3f (dragged %d px), completed across scans %.3f, one click added %.3f", grown, best,
          completed, added);

    // 2. The column: one click on the whole object (Shift+J), a group (Enter), checked, fitted (Ctrl+F), its error
    // shown, its cylinder accepted, labelled (3).
    std::vector<std::uint32_t> columnTruth;
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      if (const auto* sf = surfaceOf(truth[p]); sf && sf->className == "column") columnTruth.push_back(p);
    }
    const auto isColumn = [&](std::uint32_t t) {
      const auto* sf = surfaceOf(t);
      return sf && sf->className == "column";
    };
    QTest::keyClick(w.get(), Qt::Key_J, Qt::ShiftModifier);
    const std::optional<QPoint> onColumn = onScreen([&](std::uint32_t p) { return isColumn(truth[p]); });
    QVERIFY(onColumn);
    QTest::mouseClick(&view, Qt::LeftButton, {}, *onColumn);
    w->tasks().wait();
    enterInTheView();
    const std::uint32_t columnGroup = groups.rbegin()->first;
    const std::uint32_t columnIds[1] = {columnGroup};
    QVERIFY(doc.annotation().setSelected(columnIds, true).ok());
    QTest::keyClick(w.get(), Qt::Key_F, Qt::ControlModifier);
    w->tasks().wait();
    const auto& report = w->segmentationPanel().report();
    QVERIFY(report && report->recommended == core::PrimitiveType::Cylinder);
    qInfo("column: one click %.3f, the cylinder's inliers %.3f (coverage %.3f)",
          iou(doc.annotation().pointsOf(columnGroup), truth, isColumn),
          iou(report->fit(core::PrimitiveType::Cylinder)->inliers, truth, isColumn),
          report->fit(core::PrimitiveType::Cylinder)->coverage);
    gui::SegmentationPanel& panel = w->segmentationPanel();
    QTest::mouseClick(panel.findChild<QPushButton*>("fit2_4"), Qt::LeftButton);  // Show error
    QVERIFY(view.showingValues());
    QTest::mouseClick(panel.findChild<QPushButton*>("fit2_5"), Qt::LeftButton);  // Accept
    const std::uint32_t cylinder = groups.rbegin()->first;
    QVERIFY(groups.at(cylinder).attributes.primitive);
    QVERIFY(doc.annotation().setSelected(columnIds, false).ok());
    const std::uint32_t cylinderIds[1] = {cylinder};
    QVERIFY(doc.annotation().setSelected(cylinderIds, true).ok());
    QTest::keyClick(w.get(), Qt::Key_3);
    QCOMPARE(groups.at(cylinder).attributes.label, std::string("column"));

    // 3. Two undos (the label, the accepted cylinder) and a redo (the cylinder again, unlabelled);
    // then the label once more.
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(groups.at(cylinder).attributes.label, std::string());
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(!groups.contains(cylinder));
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QVERIFY(groups.contains(cylinder) && groups.at(cylinder).attributes.primitive);
    QVERIFY(doc.annotation().setSelected(cylinderIds, true).ok());
    QTest::keyClick(w.get(), Qt::Key_3);
    QVERIFY(doc.annotation().setSelected(cylinderIds, false).ok());

    // 4. Planes over what nobody has labelled (Ctrl+P), applied as one step; every group locked
    // (the groups panel's Lock all), so that what is selected next moves only unlocked points.
    const std::vector<std::uint32_t> tableBefore = doc.annotation().pointsOf(table);
    QTest::keyClick(w.get(), Qt::Key_P, Qt::ControlModifier);
    w->tasks().wait();
    QVERIFY(groups.size() > 4);
    QCOMPARE(doc.annotation().pointsOf(table), tableBefore);
    QPushButton* lockAll = nullptr;
    for (QPushButton* b : w->groupsPanel().findChildren<QPushButton*>()) {
      if (b->text() == "Lock all") lockAll = b;
    }
    QVERIFY(lockAll);
    QTest::mouseClick(lockAll, Qt::LeftButton);
    QVERIFY(std::all_of(groups.begin(), groups.end(), [](const auto& g) { return g.second.attributes.locked; }));

    // 5. A chair: a rectangle about it in 3D, its frustum's depth narrowed to the chair, into a
    // new group (Enter: the floor's and walls' points stay in their locked planes), labelled (2).
    std::string chairName;
    for (const auto& sf : surfaces) {
      if (sf.className == "chair") {
        chairName = sf.objectName;
        break;
      }
    }
    const auto isChair = [&](std::uint32_t t) {
      const auto* sf = surfaceOf(t);
      return sf && sf->objectName == chairName;
    };
    const selection::Projector projector(view.camera(), d.cloud);
    QRectF around;
    for (std::uint32_t p = 0; p < truth.size(); ++p) {
      if (!isChair(truth[p])) continue;
      if (const auto sp = projector.project(d.cloud.positions[p])) around = around.united(QRectF(sp->x, sp->y, 1, 1));
    }
    QVERIFY(around.width() > 5 && around.height() > 5);
    QTest::keyClick(w.get(), Qt::Key_R);
    const QRect frame = around.adjusted(-2, -2, 2, 2).toAlignedRect();
    QTest::mousePress(&view, Qt::LeftButton, {}, frame.topLeft());
    QTest::mouseMove(&view, frame.center());
    QTest::mouseMove(&view, frame.bottomRight());
    QTest::mouseRelease(&view, Qt::LeftButton, {}, frame.bottomRight());
    auto* depth = w->findChild<QSlider*>("frustumDepth");
    QVERIFY(depth->isEnabled());
    // What Enter would move: the selected points outside the locked groups.
    const auto movable = [&] {
      std::vector<std::uint32_t> ids;
      const auto groupOf = doc.annotation().pointGroups();
      for (std::uint32_t p : doc.selection().points) {
        const annotation::Group* g = doc.annotation().group(groupOf[p]);
        if (!g || !g->attributes.locked) ids.push_back(p);
      }
      return ids;
    };
    int bestDepth = 1000;
    double chairIoU = iou(movable(), truth, isChair);
    for (int v = 990; v > 0; v -= 10) {
      depth->setValue(v);
      const double now = iou(movable(), truth, isChair);
      if (now > chairIoU) chairIoU = now, bestDepth = v;
    }
    depth->setValue(bestDepth);
    enterInTheView();
    const std::uint32_t chair = groups.rbegin()->first;
    QVERIFY(!groups.at(chair).attributes.locked);
    const std::uint32_t chairIds[1] = {chair};
    QVERIFY(doc.annotation().setSelected(chairIds, true).ok());
    QTest::keyClick(w.get(), Qt::Key_2);
    QVERIFY(doc.annotation().setSelected(chairIds, false).ok());
    QCOMPARE(groups.at(chair).attributes.label, std::string("chair"));
    qInfo("%s: rectangle, depth at %d permille, locked planes left: %.3f", chairName.c_str(), bestDepth,
          iou(doc.annotation().pointsOf(chair), truth, isChair));

    // 6. The locked table under a lasso over the table and the chair: its points stay where they
    // were, the rest go into the new group (taken back after: this only checks the lock).
    QTest::keyClick(w.get(), Qt::Key_O);
    QTest::keyClick(w.get(), Qt::Key_T);  // through
    const QRect both(frame.topLeft() - QPoint(40, 40), frame.bottomRight() + QPoint(40, 40));
    QTest::mousePress(&view, Qt::LeftButton, {}, both.topLeft());
    QTest::mouseMove(&view, both.topRight());
    QTest::mouseMove(&view, both.bottomRight());
    QTest::mouseMove(&view, both.bottomLeft());
    QTest::mouseRelease(&view, Qt::LeftButton, {}, both.bottomLeft());
    QTest::keyClick(w.get(), Qt::Key_T);
    const std::vector<std::uint32_t> lassoed = doc.selection().points;
    QVERIFY(std::any_of(lassoed.begin(), lassoed.end(), [&](std::uint32_t p) { return doc.annotation().pointGroups()[p] == table; }));
    const std::size_t before = groups.size();
    enterInTheView();
    QCOMPARE(groups.size(), before + 1);
    QCOMPARE(doc.annotation().pointsOf(table), tableBefore);
    QVERIFY(doc.annotation().pointsOf(chair).empty());  // unlocked: it moved
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(groups.size(), before);
    QVERIFY(!doc.annotation().pointsOf(chair).empty());

    // 7. Exported as PLY, read back: each labelled object against its true points.
    const QString ply = m_dir.path() + "/fine-room-labels.ply";
    QVERIFY(w->exportTo(ply, true));
    auto read = io::readPly(ply.toStdString());
    QVERIFY(read.ok());
    const core::PointCloud& exported = read.value().cloud;
    QCOMPARE(exported.pointCount(), d.cloud.pointCount());
    const core::ExtraField* labels = nullptr;
    for (const core::ExtraField& f : exported.extraFields) {
      if (f.name == "label") labels = &f;
    }
    QVERIFY(labels);
    QFile mapFile(m_dir.path() + "/fine-room-labels.labels.json");
    QVERIFY(mapFile.open(QIODevice::ReadOnly));
    std::map<std::string, int> labelIds;
    for (const QJsonValue& l : QJsonDocument::fromJson(mapFile.readAll()).object()["labels"].toArray()) {
      labelIds[l.toObject()["name"].toString().toStdString()] = l.toObject()["id"].toInt();
    }
    const auto labelled = [&](const std::string& name) {
      std::vector<std::uint32_t> ids;
      for (std::uint32_t p = 0; p < exported.pointCount(); ++p) {
        if (labelIds.contains(name) && static_cast<int>(labels->values[p]) == labelIds[name]) ids.push_back(p);
      }
      return ids;
    };
    const double tableIoU = iou(labelled("table"), slab, isTop);
    const double chairExported = iou(labelled("chair"), truth, isChair);
    const double columnIoU = iou(labelled("column"), truth, isColumn);
    qInfo("exported labels against the truth: table top %.3f, %s %.3f, column %.3f", tableIoU, chairName.c_str(),
          chairExported, columnIoU);
    // Issue 15's goal, 0.95 each (when written: table top 0.957, chair 0.992, column 0.984).
    QVERIFY2(tableIoU >= 0.95 && chairExported >= 0.95 && columnIoU >= 0.95,
             qPrintable(QString("IoU: table top %1, chair %2, column %3").arg(tableIoU).arg(chairExported).arg(columnIoU)));
  }

  void aGroupIsRecolouredThroughTheColourDialog() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    const std::uint32_t id = makeMagentaGroup(*w);
    QVERIFY(id != 0);
    document::Document& doc = *w->session().document();
    QTableView& table = w->groupsPanel().view();
    const QModelIndex box = table.model()->index(0, gui::GroupListModel::Colour);
    bool chosen = false;
    whenOpen<QColorDialog>([&](QColorDialog& d) {
      d.setCurrentColor(QColor(20, 230, 40));
      chosen = true;
      d.accept();
    });
    QTest::mouseClick(table.viewport(), Qt::LeftButton, {}, table.visualRect(box).center());
    QTRY_VERIFY(chosen);
    QTRY_COMPARE(doc.annotation().group(id)->attributes.colour, (core::Rgb8{20, 230, 40}));
    w->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    QCOMPARE(table.model()->data(box, Qt::DecorationRole).value<QColor>(), QColor(20, 230, 40));
    // Drawn so: the cloud hidden, every one of the group's points on screen is that green.
    QTest::keyClick(w.get(), Qt::Key_H);
    QVERIFY(showTheCeiling(*w));
    gui::PointView& view = w->pointView();
    const auto [onScreen, green] = pointsShowing(everythingDrawn(view), view, doc.dataset().cloud, doc.annotation().pointsOf(id), 1,
                                                 [](QRgb c) { return qGreen(c) > 200 && qRed(c) < 60 && qBlue(c) < 80; });
    QVERIFY2(onScreen > 50 && green >= onScreen * 95 / 100, qPrintable(QString("%1 of %2 green").arg(green).arg(onScreen)));
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(doc.annotation().group(id)->attributes.colour, kMagenta);
  }

  // File > Import an annotation: the GLF chosen in the file dialog (its SLF beside it) replaces
  // the annotation, as one step; a pair that does not fit the scan is refused with a dialog.
  void anAnnotationIsImportedThroughTheFileMenu() {
    const QString room = freshRoom();
    const QString packet = m_dir.path() + "/imported.pcf";
    std::map<std::uint32_t, std::size_t> saved;
    {
      auto w = openWindow({room});
      QVERIFY(w);
      QVERIFY(makeMagentaGroup(*w) != 0);
      for (const auto& [id, g] : w->session().document()->annotation().groups()) saved[id] = g.pointCount;
      QVERIFY(w->saveAs(packet, true));
    }
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    document::Document& doc = *w->session().document();
    QVERIFY(doc.annotation().groups().empty());
    const QString glf = QFileInfo(packet).absolutePath() + "/" + QFileInfo(packet).completeBaseName() + ".glf";
    QVERIFY(QFile::exists(glf));
    whenOpen<QFileDialog>([glf](QFileDialog& d) {
      choose(d, glf);
    });
    w->action("importAnnotation")->trigger();
    QTRY_VERIFY(!doc.annotation().groups().empty());
    std::map<std::uint32_t, std::size_t> imported;
    for (const auto& [id, g] : doc.annotation().groups()) imported[id] = g.pointCount;
    QCOMPARE(imported, saved);
    QCOMPARE(doc.annotation().groups().begin()->second.attributes.colour, kMagenta);
    QVERIFY(w->isWindowModified());
    w->activateWindow();  // back from the dialog: window shortcuts need the active window
    QVERIFY(QTest::qWaitForWindowActive(w.get()));
    QTest::keyClick(w.get(), Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(doc.annotation().groups().empty());

    // A GLF of another scan: refused, with the file named, and nothing changed.
    const QString other = m_dir.path() + "/other.glf";
    {
      QFile f(other);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("not a GLF\n");
    }
    QFile::copy(QString(glf).replace(".glf", ".slf"), m_dir.path() + "/other.slf");
    DialogAnswer refusal;
    whenOpen<QFileDialog>([other, &refusal](QFileDialog& d) {
      refusal.arm(QMessageBox::Ok);
      choose(d, other);
    });
    w->action("importAnnotation")->trigger();
    QTRY_VERIFY(refusal.seen);
    QVERIFY2(refusal.text.contains("other.glf"), qPrintable(refusal.text));
    QVERIFY(doc.annotation().groups().empty());
  }

  void savedCloseReopenedIsTheSameAnnotation() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    QVERIFY(makeMagentaGroup(*w) != 0);
    document::Document& doc = *w->session().document();
    const std::uint32_t ids[1] = {doc.annotation().groups().begin()->first};
    QVERIFY(doc.annotation().setLabel(ids, "floor").ok());
    const core::Labelling saved = doc.annotation().toLabelling();
    const QString pcf = m_dir.path() + "/saved/room.pcf";
    QVERIFY(QDir().mkpath(m_dir.path() + "/saved"));
    QVERIFY(w->saveAs(pcf, true));
    QVERIFY(!w->isWindowModified());
    QVERIFY(w->windowTitle().startsWith("room.pcf"));
    // Export As KITTI labels, on a worker: one 32-bit label a point, the group's points labelled.
    const QString kitti = m_dir.path() + "/saved/room.label";
    QVERIFY(w->exportTo(kitti, true));
    QFile labels(kitti);
    QVERIFY(labels.open(QIODevice::ReadOnly));
    const QByteArray bytes = labels.readAll();
    const std::size_t pointCount = doc.dataset().cloud.pointCount();
    QCOMPARE(static_cast<std::size_t>(bytes.size()), pointCount * 4);
    const auto* perPoint = reinterpret_cast<const std::uint32_t*>(bytes.constData());
    const std::vector<std::uint32_t> members = doc.annotation().pointsOf(ids[0]);
    for (std::uint32_t p : members) QVERIFY(perPoint[p] != 0);
    std::size_t labelled = 0;
    for (std::size_t p = 0; p < pointCount; ++p) labelled += perPoint[p] != 0;
    QCOMPARE(labelled, members.size());
    QVERIFY(w->close());  // nothing unsaved: no question
    w.reset();

    auto again = openWindow({pcf});
    QVERIFY(again);
    QVERIFY(again->session().document()->annotation().toLabelling() == saved);
    QCOMPARE(again->groupsPanel().model().rowCount(), 1);
    QCOMPARE(again->panoramaTabs().count(), 3);
  }

  void workLeftUnsavedIsOfferedBackOnTheNextOpen() {
    const QString room = freshRoom();
    core::Labelling unsaved;
    {
      auto w = openWindow({room});
      QVERIFY(w);
      QVERIFY(makeMagentaGroup(*w) != 0);
      unsaved = w->session().document()->annotation().toLabelling();
      // The window goes without closing (as when the program is killed): the journal stays.
    }
    DialogAnswer answer;
    answer.arm(QMessageBox::Yes);
    auto w = openWindow({room});
    QVERIFY(w);
    QVERIFY(answer.seen);
    QVERIFY2(answer.text.contains("2 operations"), qPrintable(answer.text));
    QVERIFY(w->session().document()->annotation().toLabelling() == unsaved);
    QVERIFY(w->isWindowModified());
  }

  void aKilledWindowsWorkIsOfferedBackInTheNext() {
    // A child process (this program, told to) opens the room, makes two groups in its window and
    // is killed with SIGKILL: no destructor, no save.
    const QString room = freshRoom();
    QProcess child;
    child.setProcessChannelMode(QProcess::ForwardedChannels);
    child.start(QCoreApplication::applicationFilePath(), {"--edit-and-die", room});
    QVERIFY(child.waitForFinished(120000));
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);
    DialogAnswer answer;
    answer.arm(QMessageBox::Yes);
    auto w = openWindow({room});
    QVERIFY(w);
    QVERIFY(answer.seen);
    QVERIFY2(answer.text.contains("operations"), qPrintable(answer.text));
    const annotation::Annotation& a = w->session().document()->annotation();
    QCOMPARE(a.groups().size(), std::size_t{2});
    QCOMPARE(a.groups().begin()->second.attributes.label, std::string("wall"));
    QCOMPARE(a.groups().begin()->second.pointCount, patchOfScan0(w->session().document()->dataset().cloud, 20, 60, 60, 110).size());
  }

  void aTaskReportsProgressAndStopsWhenCancelledWhileTheWindowAnswers() {
    gui::TaskRunner tasks;
    double lastFraction = -1;
    QString lastMessage;
    bool finished = false, cancelledSeen = false;
    QObject::connect(&tasks, &gui::TaskRunner::progressed, [&](double f, const QString& m, double) {
      lastFraction = f, lastMessage = m;
    });
    QVERIFY(tasks.start<bool>(
        "work",
        [](core::ProgressSink& progress) {
          for (int i = 0; !progress.isCancelRequested(); ++i) {
            progress.report(std::min(0.5, i / 1000.0), "counting");
            QThread::msleep(2);
          }
          return true;
        },
        [&](bool cancelled) { finished = true, cancelledSeen = cancelled; }));
    QVERIFY(tasks.busy());
    QVERIFY(!tasks.start<bool>("another", [](core::ProgressSink&) { return false; }, [](bool) {}));  // one at a time
    // The event loop goes on meanwhile: a timer on this thread keeps firing.
    int ticks = 0;
    QTimer timer;
    QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
    timer.start(10);
    QTRY_VERIFY(lastFraction > 0);
    QCOMPARE(lastMessage, QString("counting"));
    QVERIFY(ticks > 5);
    tasks.cancel();
    QTRY_VERIFY(finished);
    QVERIFY(cancelledSeen);
    QVERIFY(!tasks.busy());
  }

  void aDroppedFileOpensAndIsAmongTheRecentOnes() {
    const QString room = freshRoom();
    auto w = std::make_unique<gui::MainWindow>();
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    // A file dropped on the window, as a file manager drops it.
    auto* data = new QMimeData;
    data->setUrls({QUrl::fromLocalFile(room)});
    QDragEnterEvent enter(QPoint(100, 100), Qt::CopyAction, data, Qt::LeftButton, {});
    QApplication::sendEvent(w.get(), &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(100, 100), Qt::CopyAction, data, Qt::LeftButton, {});
    QApplication::sendEvent(w.get(), &drop);
    QVERIFY(QTest::qWaitFor([&] { return w->session().document() != nullptr; }, 60000));
    QCOMPARE(QString::fromStdString(w->session().document()->inputs().front()), QFileInfo(room).absoluteFilePath());
    delete data;
    // File > Open recent names it first; choosing it opens it again (nothing unsaved: no question).
    QMenu* recent = w->findChild<QMenu*>("recentMenu");
    QVERIFY(recent && !recent->actions().isEmpty());
    QAction* first = recent->actions().front();
    QCOMPARE(first->text(), QFileInfo(room).fileName());
    const document::Document* before = w->session().document();
    first->trigger();
    QVERIFY(QTest::qWaitFor([&] { return w->session().document() != before && w->session().document(); }, 60000));
    QCOMPARE(QString::fromStdString(w->session().document()->inputs().front()), QFileInfo(room).absoluteFilePath());
  }

  void aCorruptFileShowsAnErrorNamingItAndChangesNothing() {
    auto w = openWindow({freshRoom()});
    QVERIFY(w);
    const document::Document* before = w->session().document();
    const QString bad = QString(PCAN_TEST_DATA_DIR "/invalid/ply_missing_z.ply");
    QVERIFY(!bad.isEmpty());
    DialogAnswer answer;
    answer.arm(QMessageBox::Ok);
    w->openFiles({bad});
    QVERIFY(QTest::qWaitFor([&] { return answer.seen; }, 30000));
    QVERIFY2(answer.text.contains("ply_missing_z.ply"), qPrintable(answer.text));
    QCOMPARE(w->session().document(), before);  // the room is still open, untouched
    QCOMPARE(w->panoramaTabs().count(), 3);
  }
};

// The child of aKilledWindowsWorkIsOfferedBackInTheNext: edits in a window, then dies by SIGKILL.
int editAndDie(const QString& room) {
  gui::MainWindow w;
  w.show();
  w.openFiles({room});
  if (!QTest::qWaitFor([&] { return w.session().document() != nullptr; }, 60000)) return 3;
  document::Document& doc = *w.session().document();
  document::TemporarySelection s;
  s.points = patchOfScan0(doc.dataset().cloud, 20, 60, 60, 110);  // the patch makeMagentaGroup takes
  doc.select(s, selection::CombineMode::Replace);
  w.groupsPanel().addGroupFromSelection();
  const std::uint32_t ids[1] = {doc.annotation().groups().begin()->first};
  if (!doc.annotation().setLabel(ids, "wall")) return 4;
  s.points = {0, 1, 2};
  doc.select(s, selection::CombineMode::Replace);
  w.groupsPanel().addGroupFromSelection();
  QTest::qWait(100);  // the window draws meanwhile, as it would
  ::kill(::getpid(), SIGKILL);
  return 5;
}

int main(int argc, char** argv) {
  gui::prepareApplication();
  QApplication app(argc, argv);
  gui::nameApplication();
  if (argc == 3 && QString(argv[1]) == "--edit-and-die") {
    QStandardPaths::setTestModeEnabled(true);
    return editAndDie(argv[2]);
  }
  MainWindowTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "main_window_test.moc"
