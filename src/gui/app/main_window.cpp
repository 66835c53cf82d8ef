#include "gui/app/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSpinBox>
#include <QTimer>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QRegularExpression>
#include <QSettings>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "annotation/groups_after.h"
#include "document/plane_detection_job.h"
#include "io/annotation/label_list.h"
#include "gui/app/selection_tools.h"
#include "gui/panels/groups_panel.h"
#include "gui/panels/segmentation_panel.h"
#include "gui/panorama/panorama_view.h"
#include "gui/viewer3d/point_view.h"
#include "gui/viewer3d/prepared_cloud.h"

namespace pcan::gui {

namespace {

constexpr int kMaxRecent = 8;

std::vector<std::string> stdPaths(const QStringList& paths) {
  std::vector<std::string> out;
  for (const QString& p : paths) out.push_back(QFileInfo(p).absoluteFilePath().toStdString());
  return out;
}

QString secondsText(double s) {
  if (s < 0) return {};
  if (s < 60) return QObject::tr("%1 s left").arg(std::max(1, static_cast<int>(s + 0.5)));
  return QObject::tr("%1 min left").arg(static_cast<int>(s / 60 + 0.5));
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), m_session(this), m_tasks(this) {
  setObjectName("MainWindow");
  setAcceptDrops(true);
  m_pointView = new PointView(m_session, this);
  connect(m_pointView, &PointView::pointClicked, this, [this](QPoint at, Qt::KeyboardModifiers keys) {
    document::Document* d = m_session.document();
    if (!d) return;
    if (isOneClick(m_session.tool())) {
      oneClick(pickedPoint(*d, m_pointView->camera(), at, m_pointView->drawnOptions()), keys);
    } else if (m_session.tool() == SelectionTool::Sphere) {
      placeSphere(pickedPoint(*d, m_pointView->camera(), at, m_pointView->drawnOptions()), keys);
    } else {
      selected(tr("Point"), gui::selectPointAt(*d, m_pointView->camera(), at, m_pointView->drawnOptions(), combineModeFor(keys)));
    }
  });
  connect(m_pointView, &PointView::shapeDrawn, this, &MainWindow::shapeDrawn);
  connect(m_pointView, &PointView::cameraStopped, this, &MainWindow::prepareScreenTool);
  connect(m_pointView, &PointView::sphereDragged, this, [this](double dx, double dy) {
    if (!m_sphere) return;
    m_sphere->moveTo(selection::moveInViewPlane(m_pointView->camera(), m_sphere->centre(), dx, dy));
    m_pointView->setSphere(std::pair{m_sphere->centre(), m_sphere->radius()});
  });
  connect(m_pointView, &PointView::sphereWheeledAlongView, this, [this](double notches) {
    if (!m_sphere) return;
    // A quarter of the radius a notch (at least 2 cm): fine enough to stop on a surface.
    m_sphere->moveTo(selection::moveAlongView(m_pointView->camera(), m_sphere->centre(),
                                              notches * std::max(0.02, m_sphere->radius() / 4)));
    m_pointView->setSphere(std::pair{m_sphere->centre(), m_sphere->radius()});
  });
  connect(m_pointView, &PointView::sphereWheeledRadius, this, [this](double notches) {
    m_sphereRadius->setValue(m_sphereRadius->value() * std::pow(1.1, notches));
  });
  m_pointView->setObjectName("PointView");
  m_panoramas = new QTabWidget;
  m_panoramas->setObjectName("Panoramas");
  m_panoramas->setDocumentMode(true);
  m_splitter = new QSplitter(Qt::Horizontal);
  m_splitter->setObjectName("ViewSplitter");
  m_pointView->widget()->setObjectName("PointViewBox");
  m_splitter->addWidget(m_pointView->widget());
  m_splitter->addWidget(m_panoramas);
  m_splitter->setStretchFactor(0, 1);
  m_splitter->setStretchFactor(1, 1);
  m_splitter->setChildrenCollapsible(false);
  setCentralWidget(m_splitter);

  m_groupsPanel = new GroupsPanel(m_session);
  m_groupsDock = new QDockWidget(tr("Groups"), this);
  m_groupsDock->setObjectName("GroupsDock");
  m_groupsDock->setWidget(m_groupsPanel);
  addDockWidget(Qt::RightDockWidgetArea, m_groupsDock);
  connect(m_groupsPanel, &GroupsPanel::failed, this, &MainWindow::showError);
  m_segmentationPanel = new SegmentationPanel(m_session);
  m_segmentationDock = new QDockWidget(tr("Segmentation"), this);
  m_segmentationDock->setObjectName("SegmentationDock");
  m_segmentationDock->setWidget(m_segmentationPanel);
  addDockWidget(Qt::RightDockWidgetArea, m_segmentationDock);
  tabifyDockWidget(m_groupsDock, m_segmentationDock);
  m_groupsDock->raise();
  connect(m_segmentationPanel, &SegmentationPanel::detectPlanesRequested, this, &MainWindow::detectPlanes);
  connect(m_segmentationPanel, &SegmentationPanel::fitRequested, this, &MainWindow::fitShapes);
  connect(m_segmentationPanel, &SegmentationPanel::visualiseRequested, this, &MainWindow::visualiseFit);
  connect(m_segmentationPanel, &SegmentationPanel::showErrorRequested, this, &MainWindow::showFitError);
  connect(m_segmentationPanel, &SegmentationPanel::acceptRequested, this, &MainWindow::acceptFit);
  connect(m_groupsPanel, &GroupsPanel::told, this, [this](const QString& m) { statusBar()->showMessage(m, 5000); });

  buildActions();
  buildMenus();
  buildStatusBar();
  connect(&m_session, &Session::documentReplaced, this, &MainWindow::documentReplaced);
  connect(&m_session, &Session::annotationChanged, this, &MainWindow::annotationChanged);
  connect(&m_session, &Session::modifiedChanged, this, &MainWindow::updateTitle);
  restoreSettings();
  documentReplaced();
}

MainWindow::~MainWindow() {
  m_tasks.cancel();
  m_tasks.wait();
  // The views let go of the document while they all still exist; this window no longer listens.
  disconnect(&m_session, nullptr, this, nullptr);
  m_session.replace(nullptr);
}

QAction* MainWindow::action(const QString& objectName) const { return findChild<QAction*>(objectName); }

PanoramaView* MainWindow::panorama(int index) const { return qobject_cast<PanoramaView*>(m_panoramas->widget(index)); }

void MainWindow::buildActions() {
  auto make = [this](const char* name, const QString& text, const QKeySequence& key, auto slot) {
    auto* a = new QAction(text, this);
    a->setObjectName(name);
    if (!key.isEmpty()) a->setShortcut(key);
    a->setShortcutContext(Qt::WindowShortcut);
    connect(a, &QAction::triggered, this, slot);
    addAction(a);
    return a;
  };
  make("open", tr("&Open..."), QKeySequence::Open, [this] {
    const QStringList paths = QFileDialog::getOpenFileNames(
        this, tr("Open a scan or a packet"), m_lastFolder,
        tr("Scans and packets (*.ply *.ptx *.pcd *.e57 *.las *.pts *.xyz *.txt *.csv *.asc *.pcf *.glf);;PLY (*.ply);;"
           "PTX scans (*.ptx);;E57 (*.e57);;PCD (*.pcd);;LAS (*.las);;Text points (*.pts *.xyz *.txt *.csv *.asc);;"
           "Packets (*.pcf *.glf);;All files (*)"));
    if (!paths.isEmpty()) openFiles(paths);
  });
  make("openWithAnnotation", tr("Open with &annotation..."), QKeySequence(), [this] {
    const QStringList scans = QFileDialog::getOpenFileNames(
        this, tr("Open a scan"), m_lastFolder,
        tr("Scans (*.ply *.ptx *.e57 *.pcd *.las *.pts *.xyz *.txt *.csv *.asc);;All files (*)"));
    if (scans.isEmpty()) return;
    const QString glf =
        QFileDialog::getOpenFileName(this, tr("Its geometric labels"), QFileInfo(scans[0]).path(), tr("GLF (*.glf)"));
    if (glf.isEmpty()) return;
    QString slf = glf;
    slf.replace(QRegularExpression("\\.glf$"), ".slf");
    if (!QFileInfo::exists(slf)) {
      slf = QFileDialog::getOpenFileName(this, tr("Its semantic labels"), QFileInfo(glf).path(), tr("SLF (*.slf)"));
    }
    if (!slf.isEmpty()) openFiles(scans, glf, slf);
  });
  make("save", tr("&Save"), QKeySequence::Save, [this] { save(); });  // on a worker
  make("saveAs", tr("Save &As..."), QKeySequence("Ctrl+Shift+S"), [this] { saveAs(); });
  make("importAnnotation", tr("&Import an annotation..."), QKeySequence(), [this] {
    document::Document* doc = m_session.document();
    if (!doc) return;
    const QString glf = QFileDialog::getOpenFileName(this, tr("Import geometric labels (its SLF beside it)"), m_lastFolder,
                                                     tr("GLF (*.glf)"));
    if (glf.isEmpty()) return;
    QString slf = glf;
    slf.replace(QRegularExpression("\\.glf$"), ".slf");
    // One undo step replacing the whole annotation; a pair that does not fit the scan is refused.
    if (auto s = doc->importLabelling(QFileInfo(glf).absoluteFilePath().toStdString(),
                                      QFileInfo(slf).absoluteFilePath().toStdString());
        !s) {
      showError(tr("Cannot import %1").arg(QFileInfo(glf).fileName()), QString::fromStdString(s.error().describe()));
    }
  });
  make("loadLabels", tr("Load a &label list..."), QKeySequence(), [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Load a label list"), m_lastFolder,
                                                      tr("Label lists (*.txt *.json);;All files (*)"));
    if (!path.isEmpty()) loadLabelList(path);
  });
  make("exportAgain", tr("&Export"), QKeySequence("Ctrl+E"), [this] {
    runExport(tr("Exporting again"), [](document::Document& d) { return d.exportAgain(); });
  });
  make("exportAs", tr("Export &As..."), QKeySequence("Ctrl+Shift+E"), [this] { exportAs(); });
  make("quit", tr("&Quit"), QKeySequence::Quit, [this] { close(); });

  make("undo", tr("&Undo"), QKeySequence::Undo, [this] {
    if (document::Document* doc = m_session.document(); doc && doc->annotation().canUndo()) {
      if (auto s = doc->annotation().undo(); !s) showError(tr("Undo"), QString::fromStdString(s.error().describe()));
    }
  });
  make("redo", tr("&Redo"), QKeySequence("Ctrl+Shift+Z"), [this] {
    if (document::Document* doc = m_session.document(); doc && doc->annotation().canRedo()) {
      if (auto s = doc->annotation().redo(); !s) showError(tr("Redo"), QString::fromStdString(s.error().describe()));
    }
  });
  make("addGroup", tr("Selection into a &new group"), QKeySequence("Ctrl+G"), [this] { m_groupsPanel->addGroupFromSelection(); });
  make("removeFromGroups", tr("Selection &out of every group"), QKeySequence("Ctrl+Shift+G"), [this] {
    document::Document* doc = m_session.document();
    if (!doc || doc->selection().empty()) return;
    std::size_t refused = 0;
    if (auto r = doc->removeSelectionFromGroups(&refused); !r) {
      showError(tr("Out of groups"), QString::fromStdString(r.error().describe()));
    } else {
      doc->clearSelection();
      if (refused) statusBar()->showMessage(tr("%1 points stayed in locked groups").arg(refused), 5000);
    }
  });
  make("clearSelection", tr("&Clear the selection"), QKeySequence(Qt::Key_Escape), [this] {
    if (document::Document* doc = m_session.document()) doc->clearSelection();
  });
  make("unite", tr("&Union of the checked groups"), QKeySequence("Ctrl+U"), [this] {
    document::Document* doc = m_session.document();
    if (!doc) return;
    const std::vector<std::uint32_t> ids = doc->annotation().selectedGroups();
    if (ids.size() < 2) {
      showError(tr("Union"), tr("Check two or more groups in the groups panel first."));
      return;
    }
    if (auto r = doc->annotation().unite(ids); !r) showError(tr("Union"), QString::fromStdString(r.error().describe()));
  });
  make("detectPlanes", tr("Detect &planes"), QKeySequence("Ctrl+P"), [this] { detectPlanes(); });
  // The selection tools (issue 15): what the left button does in the views.
  m_tools = new QActionGroup(this);
  const std::tuple<const char*, QString, const char*, SelectionTool> tools[] = {
      {"toolCamera", tr("&Navigate (no tool)"), "N", SelectionTool::Camera},
      {"toolPoint", tr("&Point or pixel"), "P", SelectionTool::Point},
      {"toolRectangle", tr("&Rectangle"), "R", SelectionTool::Rectangle},
      {"toolLasso", tr("&Lasso (drag free-hand, or click corners and double-click)"), "O", SelectionTool::Lasso},
      {"toolBrush", tr("&Brush"), "B", SelectionTool::Brush},
      {"toolSphere", tr("Sp&here (click a point; Alt+Ctrl drag, Alt+D wheel move it; Shift wheel: radius)"), "X",
       SelectionTool::Sphere},
      {"toolSmoothSurface", tr("One click: smooth &surface"), "J", SelectionTool::SmoothSurface},
      {"toolWholeObject", tr("One click: whole &object"), "Shift+J", SelectionTool::WholeObject},
      {"toolGrowColour", tr("Region growing by &colour (panoramas)"), "G", SelectionTool::GrowColour},
      {"toolGrowNormal", tr("Region growing by &normal (panoramas)"), "Shift+G", SelectionTool::GrowNormal},
  };
  for (const auto& [name, text, key, tool] : tools) {
    QAction* a = make(name, text, QKeySequence(key), [this, tool = tool] { m_session.setTool(tool); });
    a->setData(static_cast<int>(tool));
    a->setIconText(QString(text).remove('&').section(QStringLiteral(" ("), 0, 0).replace(tr("Region growing"), tr("Grow")));
    a->setCheckable(true);
    a->setChecked(tool == m_session.tool());
    m_tools->addAction(a);
  }
  connect(&m_session, &Session::toolChanged, this, [this] { toolChanged(); });
  make("completeScans", tr("Complete the selection across &scans"), QKeySequence("C"), [this] { completeAcrossScans(); });
  auto* through = make("selectThrough", tr("Lasso and brush &through (every depth, not only what shows)"), QKeySequence("T"),
                       [this] { prepareScreenTool(); });
  through->setCheckable(true);
  through->setIconText(tr("Through"));
  make("deleteChecked", tr("&Delete the checked groups"), QKeySequence("Ctrl+Shift+Del"), [this] {
    document::Document* doc = m_session.document();
    if (!doc) return;
    const std::vector<std::uint32_t> ids = doc->annotation().selectedGroups();
    if (!ids.empty()) {
      if (auto r = doc->annotation().deleteGroups(ids); !r) showError(tr("Delete"), QString::fromStdString(r.error().describe()));
    }
  });

  auto* show3d = make("show3d", tr("&3D view"), QKeySequence("Ctrl+1"), [this] { updateViewToggles(action("show3d")); });
  auto* showPanoramas = make("showPanoramas", tr("&Panoramas"), QKeySequence("Ctrl+2"), [this] { updateViewToggles(action("showPanoramas")); });
  QAction* showSegmentation = m_segmentationDock->toggleViewAction();
  showSegmentation->setObjectName("showSegmentation");
  showSegmentation->setShortcut(QKeySequence("Ctrl+4"));
  showSegmentation->setText(tr("&Segmentation panel"));
  make("fitShapes", tr("&Fit shapes to the checked groups"), QKeySequence("Ctrl+F"), [this] { fitShapes(); });
  QAction* showGroups = m_groupsDock->toggleViewAction();
  showGroups->setObjectName("showGroups");
  showGroups->setShortcut(QKeySequence("Ctrl+3"));
  showGroups->setText(tr("&Groups panel"));
  for (QAction* a : {show3d, showPanoramas}) a->setCheckable(true), a->setChecked(true);
  auto* below = make("panoramasBelow", tr("Panoramas &below the 3D view"), QKeySequence(), [this] {
    m_splitter->setOrientation(action("panoramasBelow")->isChecked() ? Qt::Vertical : Qt::Horizontal);
  });
  below->setCheckable(true);
  auto* hideCloud = make("hideCloud", tr("&Hide the cloud (groups only)"), QKeySequence("H"), [this] {
    m_pointView->setShowCloud(!action("hideCloud")->isChecked());
  });
  hideCloud->setCheckable(true);
  auto* byLabel = make("colourByLabel", tr("Colour groups by &label"), QKeySequence("L"), [this] {
    GroupColours c = m_session.groupColours();
    c.byLabel = action("colourByLabel")->isChecked();
    m_session.setGroupColours(std::move(c));
  });
  byLabel->setCheckable(true);
  auto* fly = make("flyCamera", tr("F&ly camera"), QKeySequence("Ctrl+C"), [this] {
    m_pointView->setFlying(action("flyCamera")->isChecked());
  });
  fly->setCheckable(true);
  make("viewSettings", tr("&View settings..."), QKeySequence(), [this] { editViewSettings(); });
  make("selectionSettings", tr("&Selection settings..."), QKeySequence(), [this] { editSelectionSettings(); });
  auto* cut = make("cutCeiling", tr("Cut away the &ceiling"), QKeySequence("K"), [this] {
    m_pointView->setCutCeiling(action("cutCeiling")->isChecked());
  });
  cut->setCheckable(true);
  cut->setChecked(true);
  make("fitView", tr("&Fit view"), QKeySequence("F"), [this] { m_pointView->fitView(); });
  make("resetView", tr("&First view"), QKeySequence("0"), [this] { m_pointView->resetView(); });
  // The keypad's 7, 1 and 3 as in Blender (Ctrl+Alt and the digit without a keypad): the digits
  // above the letters are the label keys.
  const std::tuple<const char*, QString, Qt::Key, StandardView> views[] = {
      {"topView", tr("&Top view"), Qt::Key_7, StandardView::Top},
      {"frontView", tr("F&ront view"), Qt::Key_1, StandardView::Front},
      {"sideView", tr("&Side view"), Qt::Key_3, StandardView::Side},
  };
  for (const auto& [name, text, key, view] : views) {
    QAction* a = make(name, text, QKeySequence(Qt::KeypadModifier | key), [this, view = view] { m_pointView->setStandardView(view); });
    a->setShortcuts({QKeySequence(Qt::KeypadModifier | key), QKeySequence(Qt::ControlModifier | Qt::AltModifier | key)});
  }
  make("biggerPoints", tr("&Bigger points"), QKeySequence("+"), [this] {
    DrawSettings s = m_pointView->settings();
    s.pointSizePx = std::min(10.0f, s.pointSizePx + 1);
    m_pointView->setSettings(s);
  });
  make("smallerPoints", tr("S&maller points"), QKeySequence("-"), [this] {
    DrawSettings s = m_pointView->settings();
    s.pointSizePx = std::max(1.0f, s.pointSizePx - 1);
    m_pointView->setSettings(s);
  });
  m_colourModes = new QActionGroup(this);
  for (ColourMode mode : {ColourMode::Own, ColourMode::Intensity, ColourMode::Normal, ColourMode::Height, ColourMode::Curvature}) {
    auto* a = new QAction(QString::fromStdString(nameOf(mode)), m_colourModes);
    a->setObjectName(QStringLiteral("colour%1").arg(static_cast<int>(mode)));
    a->setCheckable(true);
    a->setData(static_cast<int>(mode));
    connect(a, &QAction::triggered, this, [this, mode] { m_pointView->setColourMode(mode); });
  }
  buildAnnotatingKeys();
  make("shortcuts", tr("&Keyboard shortcuts"), QKeySequence::HelpContents, [this] { showShortcuts(); });
  make("about", tr("&About PointCloudAnnotator"), QKeySequence(), [this] {
    QMessageBox::about(this, tr("About PointCloudAnnotator"),
                       tr("<b>PointCloudAnnotator</b> %1<br>Geometric and semantic annotation of 3D point clouds.")
                           .arg(QApplication::applicationVersion()));
  });
}

void MainWindow::buildMenus() {
  // The menus as lists of actions by name; an empty name is a separator.
  auto fill = [this](QMenu* menu, std::initializer_list<const char*> names) {
    for (const char* name : names) {
      if (*name) {
        menu->addAction(action(name));
      } else {
        menu->addSeparator();
      }
    }
  };
  QMenu* file = menuBar()->addMenu(tr("&File"));
  fill(file, {"open", "openWithAnnotation", "importAnnotation", "loadLabels"});
  m_recentMenu = file->addMenu(tr("Open &recent"));
  m_recentMenu->setObjectName("recentMenu");
  fill(file, {"", "save", "saveAs", "", "exportAgain", "exportAs", "", "quit"});
  rebuildRecentMenu();

  fill(menuBar()->addMenu(tr("&Operations")), {"undo", "redo", "", "addGroup", "removeFromGroups", "clearSelection", "",
                                                "unite", "deleteChecked", "", "detectPlanes", "fitShapes"});

  QMenu* tools = menuBar()->addMenu(tr("&Selection"));
  fill(tools, {"toolCamera", "toolPoint", "toolRectangle", "toolLasso", "toolBrush", "selectThrough", "",
               "toolSmoothSurface", "toolWholeObject", "", "toolGrowColour", "toolGrowNormal", "completeScans", "",
               "clearSelection"});
  QToolBar* bar = addToolBar(tr("Selection tools"));
  bar->setObjectName("SelectionToolBar");
  bar->addActions(m_tools->actions());
  bar->addSeparator();
  bar->addAction(action("selectThrough"));
  bar->addAction(action("completeScans"));
  action("completeScans")->setIconText(tr("Complete"));
  m_brushRadius = new QSpinBox;
  m_brushRadius->setObjectName("brushRadius");
  m_brushRadius->setRange(2, 200);
  m_brushRadius->setValue(15);
  m_brushRadius->setPrefix(tr("Brush "));
  m_brushRadius->setSuffix(tr(" px"));
  m_brushRadius->setToolTip(tr("The brush's radius on screen"));
  connect(m_brushRadius, &QSpinBox::valueChanged, this, [this](int r) { m_pointView->setBrushRadius(r); });
  bar->addWidget(m_brushRadius);
  m_sphereRadius = new QDoubleSpinBox;
  m_sphereRadius->setObjectName("sphereRadius");
  m_sphereRadius->setRange(0.01, 20);
  m_sphereRadius->setDecimals(2);
  m_sphereRadius->setSingleStep(0.05);
  m_sphereRadius->setValue(0.25);
  m_sphereRadius->setPrefix(tr("Sphere "));
  m_sphereRadius->setSuffix(tr(" m"));
  m_sphereRadius->setToolTip(tr("The selection sphere's radius (Shift and the wheel over the 3D view)"));
  connect(m_sphereRadius, &QDoubleSpinBox::valueChanged, this, [this](double r) {
    if (!m_sphere) return;
    m_sphere->setRadius(r);
    m_pointView->setSphere(std::pair{m_sphere->centre(), m_sphere->radius()});
  });
  bar->addWidget(m_sphereRadius);
  m_frustumDepth = new QSlider(Qt::Horizontal);
  m_frustumDepth->setObjectName("frustumDepth");
  m_frustumDepth->setRange(1, 1000);
  m_frustumDepth->setValue(1000);
  m_frustumDepth->setMaximumWidth(140);
  m_frustumDepth->setToolTip(tr("The rectangle's frustum: how deep it reaches, from its nearest point to its farthest"));
  m_frustumDepth->setEnabled(false);
  connect(m_frustumDepth, &QSlider::valueChanged, this, &MainWindow::frustumDepthChanged);
  m_frustumReset = new QToolButton;
  m_frustumReset->setObjectName("frustumReset");
  m_frustumReset->setText(tr("Reset"));
  m_frustumReset->setToolTip(tr("Drop the frustum (its selection stays); the next rectangle makes a new one"));
  m_frustumReset->setEnabled(false);
  connect(m_frustumReset, &QToolButton::clicked, this, &MainWindow::resetFrustum);
  bar->addWidget(new QLabel(tr(" Depth ")));
  bar->addWidget(m_frustumDepth);
  bar->addWidget(m_frustumReset);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  fill(view, {"show3d", "showPanoramas", "showGroups", "showSegmentation", "panoramasBelow", ""});
  view->addMenu(tr("&Colour points by"))->addActions(m_colourModes->actions());
  fill(view, {"colourByLabel", "hideCloud", "cutCeiling", "biggerPoints", "smallerPoints", "", "fitView", "resetView",
              "topView", "frontView", "sideView", "flyCamera"});
  QMenu* up = view->addMenu(tr("&Up axis (transform the 3D model)"));
  auto* ups = new QActionGroup(this);
  const std::pair<QString, Eigen::Vector3d> axes[] = {{"+Z", Eigen::Vector3d::UnitZ()}, {"-Z", -Eigen::Vector3d::UnitZ()},
                                                      {"+Y", Eigen::Vector3d::UnitY()}, {"-Y", -Eigen::Vector3d::UnitY()},
                                                      {"+X", Eigen::Vector3d::UnitX()}, {"-X", -Eigen::Vector3d::UnitX()}};
  for (const auto& [name, axis] : axes) {
    QAction* a = up->addAction(name, this, [this, axis = axis] { m_pointView->setUpAxis(axis); });
    a->setObjectName("up" + name);
    a->setCheckable(true);
    a->setChecked(name == "+Z");
    ups->addAction(a);
  }

  fill(menuBar()->addMenu(tr("&Settings")), {"viewSettings", "selectionSettings"});
  fill(menuBar()->addMenu(tr("&Help")), {"shortcuts", "about"});
}

void MainWindow::buildStatusBar() {
  m_cloudLabel = new QLabel;
  m_taskLabel = new QLabel;
  m_taskProgress = new QProgressBar;
  m_taskProgress->setRange(0, 1000);
  m_taskProgress->setMaximumWidth(220);
  m_taskCancel = new QToolButton;
  m_taskCancel->setText(tr("Cancel"));
  m_toolHint = new QLabel;
  m_toolHint->setObjectName("toolHint");
  statusBar()->addWidget(m_cloudLabel, 1);
  statusBar()->addWidget(m_toolHint, 2);
  statusBar()->addPermanentWidget(m_taskLabel);
  statusBar()->addPermanentWidget(m_taskProgress);
  statusBar()->addPermanentWidget(m_taskCancel);
  for (QWidget* w : {static_cast<QWidget*>(m_taskLabel), static_cast<QWidget*>(m_taskProgress), static_cast<QWidget*>(m_taskCancel)}) w->hide();
  connect(m_taskCancel, &QToolButton::clicked, &m_tasks, &TaskRunner::cancel);
  connect(&m_tasks, &TaskRunner::started, this, [this](const QString& title) {
    m_taskLabel->setText(title);
    m_taskProgress->setValue(0);
    for (QWidget* w : {static_cast<QWidget*>(m_taskLabel), static_cast<QWidget*>(m_taskProgress), static_cast<QWidget*>(m_taskCancel)}) w->show();
  });
  connect(&m_tasks, &TaskRunner::progressed, this, [this](double f, const QString& message, double left) {
    m_taskProgress->setValue(static_cast<int>(f * 1000));
    m_taskProgress->setFormat(message.isEmpty() ? QStringLiteral("%p%") : message + QStringLiteral(" %p%"));
    m_taskLabel->setText(m_taskLabel->text().section(" \u2014 ", 0, 0) + (left >= 0 ? " \u2014 " + secondsText(left) : QString()));
  });
  connect(&m_tasks, &TaskRunner::finished, this, [this] {
    for (QWidget* w : {static_cast<QWidget*>(m_taskLabel), static_cast<QWidget*>(m_taskProgress), static_cast<QWidget*>(m_taskCancel)}) w->hide();
  });
}

void MainWindow::openFiles(const QStringList& paths, const QString& glf, const QString& slf) {
  if (paths.isEmpty()) return;
  if (refusedWhileBusy(tr("Open"))) return;
  if (!maybeSaveFirst(tr("opening %1").arg(QFileInfo(paths[0]).fileName()))) return;
  m_lastFolder = QFileInfo(paths[0]).absolutePath();
  document::OpenOptions options;
  options.glf = glf.isEmpty() ? std::string() : QFileInfo(glf).absoluteFilePath().toStdString();
  options.slf = slf.isEmpty() ? std::string() : QFileInfo(slf).absoluteFilePath().toStdString();
  const std::vector<std::string> inputs = stdPaths(paths);
  const GroupColours colours = m_session.groupColours();
  m_tasks.start<OpenedDocument>(
      tr("Opening %1").arg(QFileInfo(paths[0]).fileName()),
      [inputs, options, colours](core::ProgressSink& progress) mutable {
        core::ProgressRange reading(&progress, 0, 0.9);
        options.load.progress = &reading;
        OpenedDocument o{document::Document::open(inputs, options), nullptr, {}};
        if (!o.document) return o;
        document::Document& doc = *o.document.value();
        // The journal starts here too (its header hashes the whole annotation) unless the window
        // must ask first: work of a crashed session to recover, or a journal it cannot read.
        if (doc.recoverable() == 0 && doc.journalProblem().empty()) (void)doc.startJournal();
        progress.report(0.9, "preparing the views");
        const core::Dataset& d = doc.dataset();
        // The 3D view draws the octree's pages (the screen tools use the same tree).
        o.cloud = std::make_unique<PreparedCloud>(prepareCloud(d.cloud, doc.indexes().octree(), firstColourMode(d.cloud)));
        for (std::size_t m = 0; m < d.maps.size(); ++m) {
          auto picture = std::make_unique<PanoramaPicture>(d, m);
          picture->setGroupColours(colours);
          picture->redrawAll(doc.annotation(), doc.selection());
          o.pictures.push_back(std::move(picture));
        }
        // No k-d tree: nothing the window does yet reads one, and at 50 M points it is 0.8 GB
        // (16 bytes a point) that the window's memory goal (1.5x the dataset's) has no room for.
        // The tools that need it (issue 15: one click, completion across scans) build it then.
        return o;
      },
      [this, paths](OpenedDocument o) { opened(std::move(o), paths); });
}

void MainWindow::opened(OpenedDocument prepared, const QStringList& paths) {
  core::Result<std::unique_ptr<document::Document>>& result = prepared.document;
  if (!result) {
    if (result.error().code != core::ErrorCode::Cancelled) {
      showError(tr("Cannot open %1").arg(QFileInfo(paths[0]).fileName()), QString::fromStdString(result.error().describe()));
    }
    return;
  }
  std::unique_ptr<document::Document> doc = std::move(result).value();
  if (doc->recoverable() > 0) {
    const auto answer = QMessageBox::question(
        this, tr("Recover unsaved work?"),
        tr("The journal %1 holds %2 operations on %3 that were never saved (the program ended without saving).\n\n"
           "Recover them? (No discards them.)")
            .arg(QString::fromStdString(doc->journalPath()))
            .arg(doc->recoverable())
            .arg(QFileInfo(paths[0]).fileName()),
        QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
    if (answer == QMessageBox::Yes) {
      if (auto n = doc->recover(); !n) showError(tr("Recovery failed"), QString::fromStdString(n.error().describe()));
    } else {
      (void)doc->startJournal(true);
    }
  } else {
    if (!doc->journalProblem().empty()) {
      showError(tr("The journal found cannot be recovered"),
                QString::fromStdString(doc->journalProblem()) + tr("\n\nA new journal starts over it."));
    }
    if (auto s = doc->journaling() ? core::Status{} : doc->startJournal(true); !s) {
      showError(tr("No journal"), QString::fromStdString(s.error().describe()) +
                                      tr("\n\nYou can work, but a crash would lose what is not saved."));
    }
  }
  addRecentFile(paths);
  // Recovery replayed edits the prepared views do not show: those are made again here.
  const bool stillAsPrepared = !doc->modified();
  if (stillAsPrepared) m_preparedPictures = std::move(prepared.pictures);
  m_session.replace(std::move(doc));
  m_preparedPictures.clear();
  if (stillAsPrepared && prepared.cloud) m_pointView->adopt(std::move(*prepared.cloud));
  m_session.refreshModified();
}

void MainWindow::documentReplaced() {
  m_regionDrag.reset();
  m_screenDrag.reset();
  m_sphere.reset();
  m_pointView->setSphere(std::nullopt);
  resetFrustum();
  m_growPrepared = {};
  while (m_panoramas->count() > 0) {
    QWidget* w = m_panoramas->widget(0);
    m_panoramas->removeTab(0);
    delete w;
  }
  const document::Document* doc = m_session.document();
  if (doc) {
    const core::Dataset& d = doc->dataset();
    for (std::size_t m = 0; m < d.maps.size(); ++m) {
      std::unique_ptr<PanoramaPicture> picture;
      if (m < m_preparedPictures.size()) picture = std::move(m_preparedPictures[m]);
      auto* view = new PanoramaView(m_session, m, std::move(picture));
      view->setObjectName(QStringLiteral("Panorama%1").arg(m));
      connect(view, &PanoramaView::growPressed, this, &MainWindow::growPressed);
      connect(view, &PanoramaView::growDragged, this, [this](std::size_t, double distance, double diagonal) {
        growDragged(distance, diagonal);
      });
      connect(view, &PanoramaView::growReleased, this, [this] { m_regionDrag.reset(); });
      connect(view, &PanoramaView::pixelClicked, this, [this](std::size_t map, std::uint32_t pixel, Qt::KeyboardModifiers keys) {
        document::Document* open = m_session.document();
        if (!open) return;
        if (isOneClick(m_session.tool())) {
          const std::int32_t point = open->dataset().maps[map].pointIndex[pixel];
          oneClick(point >= 0 ? std::optional<std::uint32_t>(static_cast<std::uint32_t>(point)) : std::nullopt, keys);
        } else {
          selected(tr("Pixel"), gui::selectPixel(*open, map, pixel, combineModeFor(keys)));
        }
      });
      const QString name = QFileInfo(QString::fromStdString(d.maps[m].name)).fileName();
      m_panoramas->addTab(view, name.isEmpty() ? tr("Scan %1").arg(m + 1) : name);
    }
    const QString points = QLocale().toString(static_cast<qulonglong>(d.cloud.pointCount()));
    const QString maps = d.maps.empty() ? QString() : d.maps.size() == 1 ? tr(", 1 panoramic map") : tr(", %1 panoramic maps").arg(d.maps.size());
    m_cloudLabel->setText(tr("%1 points%2 (%3)").arg(points, maps, QString::fromStdString(d.sourceFormat)));
    for (QAction* a : m_colourModes->actions()) {
      a->setEnabled(available(static_cast<ColourMode>(a->data().toInt()), d.cloud));
      a->setChecked(a->data().toInt() == static_cast<int>(m_pointView->colourMode()));
    }
  } else {
    m_cloudLabel->setText(tr("Nothing open: File > Open, or drop a scan here"));
  }
  // A PLY has no panoramas: the 3D view alone (at least one of the two stays shown).
  m_panoramas->setVisible(doc && !doc->dataset().maps.empty() && action("showPanoramas")->isChecked());
  for (const char* name : {"save", "saveAs", "exportAs", "exportAgain", "addGroup", "removeFromGroups", "unite", "deleteChecked", "detectPlanes", "importAnnotation", "completeScans", "fitShapes"}) {
    action(name)->setEnabled(doc != nullptr);
  }
  updateTitle();
  updateUndoActions();
  // What the tools need, built on workers now that the points and their normals are loaded: the
  // octree (and the one-click tools' curvature where the file gave none), each map's region hierarchy.
  if (document::Document* open = m_session.document()) open->indexes().prepare();
  prepareRegionGrowing();
}

void MainWindow::annotationChanged() { updateUndoActions(); }

void MainWindow::updateUndoActions() {
  const document::Document* doc = m_session.document();
  const bool canUndo = doc && doc->annotation().canUndo(), canRedo = doc && doc->annotation().canRedo();
  action("undo")->setEnabled(canUndo);
  action("redo")->setEnabled(canRedo);
  action("undo")->setText(canUndo ? tr("&Undo %1").arg(QString::fromStdString(doc->annotation().undoSteps().back().description)) : tr("&Undo"));
  action("redo")->setText(canRedo ? tr("&Redo %1").arg(QString::fromStdString(doc->annotation().redoSteps().back().description)) : tr("&Redo"));
}

void MainWindow::updateTitle() {
  const document::Document* doc = m_session.document();
  QString name = tr("PointCloudAnnotator");
  if (doc) {
    const std::string shown = doc->packet() ? doc->packet()->pcf : doc->inputs().front();
    name = QFileInfo(QString::fromStdString(shown)).fileName() + (doc->inputs().size() > 1 && !doc->packet() ? tr(" and %1 more").arg(doc->inputs().size() - 1) : QString());
    name += QStringLiteral("[*] \u2014 PointCloudAnnotator");
  }
  setWindowTitle(name);
  setWindowModified(doc && doc->modified());
}

void MainWindow::updateViewToggles(QAction* changed) {
  QAction* show3d = action("show3d");
  QAction* showPanoramas = action("showPanoramas");
  const bool hasMaps = m_session.document() && !m_session.document()->dataset().maps.empty();
  // At least one of the 3D view and the panoramas stays shown (thesis).
  if (!show3d->isChecked() && (!showPanoramas->isChecked() || !hasMaps)) {
    (changed == show3d ? show3d : showPanoramas)->setChecked(true);
    if (!hasMaps) show3d->setChecked(true);
  }
  m_pointView->widget()->setVisible(show3d->isChecked());
  m_panoramas->setVisible(showPanoramas->isChecked() && hasMaps);
}

void MainWindow::toolChanged() {
  const SelectionTool tool = m_session.tool();
  if (tool != SelectionTool::Rectangle) resetFrustum();
  if (tool != SelectionTool::Sphere && m_sphere) {
    m_sphere.reset();  // the selection it made stays
    m_pointView->setSphere(std::nullopt);
  }
  for (QAction* a : m_tools->actions()) a->setChecked(a->data().toInt() == static_cast<int>(tool));
  const QString keys = tr("Shift adds, Alt takes away, Shift+Alt keeps the overlap; Ctrl moves the camera");
  switch (tool) {
    case SelectionTool::Camera: m_toolHint->clear(); break;
    case SelectionTool::Point: m_toolHint->setText(tr("Point: click a point in 3D or a pixel in a panorama (%1)").arg(keys)); break;
    case SelectionTool::Rectangle:
      prepareScreenTool();
      m_toolHint->setText(tr("Rectangle: drag over the 3D view to select the points inside, at every depth (%1)").arg(keys));
      break;
    case SelectionTool::Lasso:
      prepareScreenTool();
      m_toolHint->setText(tr("Lasso: drag around points in 3D, or click corners and double-click to close; what shows "
                             "unless Through (T) (%1)").arg(keys));
      break;
    case SelectionTool::Brush:
      prepareScreenTool();
      m_toolHint->setText(tr("Brush: drag over points in 3D to paint them, %1 px about the mouse; what shows unless "
                             "Through (T) (%2)").arg(m_brushRadius->value()).arg(keys));
      break;
    case SelectionTool::Sphere:
      m_toolHint->setText(tr("Sphere: click a point to place it there; Alt+Ctrl and drag moves it across the view, Alt+D "
                             "and the wheel along it, Shift and the wheel (or the tool bar) sets its radius (%1)").arg(keys));
      break;
    case SelectionTool::SmoothSurface:
    case SelectionTool::WholeObject:
      m_toolHint->setText(tool == SelectionTool::SmoothSurface
                              ? tr("One click: the smooth surface under the click, in 3D or a panorama (%1)").arg(keys)
                              : tr("One click: the whole object under the click, its table or floor set aside (%1)").arg(keys));
      break;
    case SelectionTool::GrowColour:
    case SelectionTool::GrowNormal:
      m_toolHint->setText(tr("Region growing by %1: press on a panorama's pixel and drag away from it to raise the "
                             "threshold, let go when the region is right (%2)")
                              .arg(tool == SelectionTool::GrowColour ? tr("colour") : tr("normal angle"), keys));
      prepareRegionGrowing();
      break;
  }
}

void MainWindow::selected(const QString& tool, const core::Result<std::size_t>& answer) {
  if (!answer) showError(tool, QString::fromStdString(answer.error().describe()));
}

void MainWindow::detectPlanes() {
  document::Document* doc = m_session.document();
  if (!doc) return;
  if (refusedWhileBusy(tr("Detect planes"))) return;
  auto job = std::make_shared<document::PlaneDetectionJob>(*doc, segmentation::SegmentScope::Unlabelled,
                                                           m_segmentationPanel->planeOptions());
  const document::Document* started = doc;
  m_tasks.start<bool>(
      tr("Detecting planes"),
      [job](core::ProgressSink& progress) {
        // The job runs on its own worker; this one relays its progress and the Cancel.
        while (!job->ready()) {
          progress.report(job->progress(), "detecting planes");
          if (progress.isCancelRequested()) job->cancel();
          QThread::msleep(50);
        }
        return true;
      },
      [this, job, started](bool) {
        if (m_session.document() != started) return;  // another file was opened meanwhile: nothing to apply to
        applyPlanes(job);
      });
}

void MainWindow::applyPlanes(const std::shared_ptr<document::PlaneDetectionJob>& job) {
  // The step moves millions of points: it is built on a worker, with edits blocked so that the
  // annotation it reads stays as it is, and only made here.
  const document::Document* started = m_session.document();
  setEditsBlocked(true);
  struct Applying {
    core::Result<segmentation::PlannedPlaneGroups> planned;
    core::Array<std::uint32_t> slotGroups;  // the 3D view's groups after the step, in its order
  };
  m_tasks.start<Applying>(
      tr("Applying the planes"),
      [job, started, order = m_pointView->drawOrder()](core::ProgressSink&) {
        Applying a{job->plan(*started), {}};
        // The 3D view's part too, so that the window's thread only copies it up (gathering it
        // there took 40 ms at 5.8 M points).
        if (a.planned && order && order->size() == started->dataset().cloud.pointCount()) {
          const core::Array<std::uint32_t> after =
              annotation::pointGroupsAfter(started->annotation().pointGroups(), a.planned.value().change);
          a.slotGroups = order->permuted(std::span<const std::uint32_t>(after));
        }
        return a;
      },
      [this, job, started](Applying applying) {
        setEditsBlocked(false);
        document::Document* now = m_session.document();
        if (now != started) return;
        core::Result<segmentation::PlannedPlaneGroups>& planned = applying.planned;
        if (planned && !applying.slotGroups.empty() && now->annotation().changeCount() == planned.value().plannedAt) {
          m_pointView->expectGroups(std::move(applying.slotGroups), planned.value().plannedAt + 1);
        }
        core::Result<segmentation::PlaneGroups> planes =
            planned ? job->commit(*now, std::move(planned).value()) : core::Result<segmentation::PlaneGroups>(planned.error());
        if (!planes) {
          if (planes.error().code != core::ErrorCode::Cancelled) {
            showError(tr("Plane detection failed"), QString::fromStdString(planes.error().describe()));
          }
          return;
        }
        statusBar()->showMessage(tr("%1 planes detected").arg(planes.value().groups.size()), 5000);
      });
}

bool MainWindow::save(bool waitUntilWritten) {
  document::Document* doc = m_session.document();
  if (!doc) return false;
  if (!doc->packet()) return saveAs({}, waitUntilWritten);
  return startSave({}, waitUntilWritten);
}

bool MainWindow::saveAs(const QString& given, bool waitUntilWritten) {
  document::Document* doc = m_session.document();
  if (!doc) return false;
  QString pcf = given;
  if (pcf.isEmpty()) {
    const QFileInfo first(QString::fromStdString(doc->inputs().front()));
    pcf = QFileDialog::getSaveFileName(this, tr("Save as a packet"), first.absolutePath() + "/" + first.completeBaseName() + ".pcf",
                                       tr("Packets (*.pcf)"));
    if (pcf.isEmpty()) return false;
  }
  if (!pcf.endsWith(".pcf", Qt::CaseInsensitive)) pcf += ".pcf";
  return startSave(QFileInfo(pcf).absoluteFilePath(), waitUntilWritten);
}

bool MainWindow::startSave(const QString& saveAsPcf, bool waitUntilWritten) {
  document::Document* doc = m_session.document();
  if (refusedWhileBusy(tr("Save"))) return false;
  const QString failed = saveAsPcf.isEmpty() ? tr("Save failed: the files on disk are as they were")
                                             : tr("Save As failed: nothing was replaced");
  auto pending = doc->prepareSave(saveAsPcf.toStdString());
  if (!pending) {
    showError(failed, QString::fromStdString(pending.error().describe()));
    return false;
  }
  std::shared_ptr<document::Document::PendingSave> p = std::move(pending).value();
  // The files are written on a worker from what was taken; no edit may come in between.
  setEditsBlocked(true);
  auto succeeded = std::make_shared<bool>(false);
  const QString shown = QFileInfo(QString::fromStdString(p->saveAs ? p->to.pcf : p->to.glf)).fileName();
  m_tasks.start<core::Status>(
      tr("Saving %1").arg(shown), [p](core::ProgressSink&) { return document::Document::writeSave(*p); },
      [this, p, doc, failed, succeeded](core::Status written) {
        setEditsBlocked(false);
        if (m_session.document() != doc) return;
        core::Status s = written ? doc->finishSave(*p) : written;
        if (!s) {
          showError(failed, QString::fromStdString(s.error().describe()));
          return;
        }
        *succeeded = true;
        m_session.refreshModified();
        updateTitle();
        if (p->saveAs) addRecentFile({QString::fromStdString(p->to.pcf)});
        statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(p->to.glf)), 4000);
      });
  if (!waitUntilWritten) return true;
  m_tasks.wait();
  return *succeeded;
}

void MainWindow::setEditsBlocked(bool blocked) {
  m_groupsDock->widget()->setEnabled(!blocked);
  m_segmentationDock->widget()->setEnabled(!blocked);
  for (const char* name : {"save", "saveAs", "undo", "redo", "addGroup", "removeFromGroups", "clearSelection", "unite",
                           "deleteChecked", "detectPlanes", "completeScans", "fitShapes", "exportAs", "exportAgain", "open", "openWithAnnotation", "importAnnotation"}) {
    action(name)->setEnabled(!blocked && (m_session.document() != nullptr || QString(name).startsWith("open")));
  }
  if (!blocked) updateUndoActions();
}

void MainWindow::loadLabelList(const QString& path) {
  auto list = io::readLabelList(QFileInfo(path).absoluteFilePath().toStdString());
  if (!list) {
    showError(tr("Cannot load the label list"), QString::fromStdString(list.error().describe()));
    return;
  }
  QStringList names;
  GroupColours colours = m_session.groupColours();
  for (const io::LabelEntry& e : list.value()) {
    names << QString::fromStdString(e.name);
    if (e.colour) colours.labelColours[e.name] = *e.colour;
  }
  m_groupsPanel->setKnownLabels(names);
  m_session.setGroupColours(std::move(colours));
  QSettings().setValue("labelList", QFileInfo(path).absoluteFilePath());
  statusBar()->showMessage(tr("%1 labels from %2").arg(names.size()).arg(QFileInfo(path).fileName()), 4000);
}

void MainWindow::editViewSettings() {
  QDialog dialog(this);
  dialog.setObjectName("ViewSettingsDialog");
  dialog.setWindowTitle(tr("View settings"));
  DrawSettings d = m_pointView->settings();
  auto* size = new QDoubleSpinBox;
  size->setRange(1, 10);
  size->setValue(d.pointSizePx);
  size->setSuffix(" px");
  auto* budget = new QSpinBox;
  budget->setRange(20000, 50000000);
  budget->setSingleStep(50000);
  budget->setValue(static_cast<int>(d.initialBudget));
  budget->setToolTip(tr("Points in a moving frame before the first one is measured; then it follows the frame target"));
  auto* target = new QSpinBox;
  target->setRange(10, 500);
  target->setValue(static_cast<int>(d.frameTargetMs));
  target->setSuffix(" ms");
  auto* still = new QSpinBox;
  still->setRange(20, 2000);
  still->setValue(d.stillAfterMs);
  still->setSuffix(" ms");
  still->setToolTip(tr("How long after the last move the view starts drawing every point"));
  auto* form = new QFormLayout(&dialog);
  form->addRow(tr("Point size"), size);
  form->addRow(tr("Point budget of a moving frame"), budget);
  form->addRow(tr("Frame time target"), target);
  form->addRow(tr("Refine after the camera stops for"), still);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  form->addRow(buttons);
  if (dialog.exec() != QDialog::Accepted) return;
  d.pointSizePx = static_cast<float>(size->value());
  d.initialBudget = static_cast<std::size_t>(budget->value());
  d.frameTargetMs = target->value();
  d.stillAfterMs = still->value();
  m_pointView->setSettings(d);
  saveSettings();
}

void MainWindow::exportAs() {
  document::Document* doc = m_session.document();
  if (!doc) return;
  QString filter;
  const QFileInfo first(QString::fromStdString(doc->inputs().front()));
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export the labels"), first.absolutePath() + "/" + first.completeBaseName() + "-labels.ply",
      tr("PLY with a label per point (*.ply);;KITTI labels (*.label);;Summary, CSV (*.csv);;Summary, JSON (*.json)"), &filter);
  if (!path.isEmpty()) exportTo(path);
}

bool MainWindow::exportTo(const QString& path, bool waitUntilWritten) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  const std::string format = suffix == "label" ? "kitti" : suffix == "csv" ? "summary-csv" : suffix == "json" ? "summary-json" : "ply";
  const std::string target = QFileInfo(path).absoluteFilePath().toStdString();
  return runExport(tr("Exporting %1").arg(QFileInfo(path).fileName()),
                   [format, target](document::Document& d) { return d.exportAs(format, target); }, waitUntilWritten);
}

bool MainWindow::runExport(const QString& title, std::function<core::Status(document::Document&)> exportIt,
                           bool waitUntilWritten) {
  document::Document* doc = m_session.document();
  if (!doc) return false;
  if (refusedWhileBusy(tr("Export"))) return false;
  auto succeeded = std::make_shared<bool>(false);
  // An export only reads the document (and notes where it went): on a worker, with edits blocked,
  // nothing else touches it meanwhile; the views go on reading and drawing it.
  setEditsBlocked(true);
  m_tasks.start<core::Status>(
      title, [doc, exportIt](core::ProgressSink&) { return exportIt(*doc); },
      [this, succeeded](core::Status s) {
        setEditsBlocked(false);
        if (!s) {
          showError(tr("Export failed"), QString::fromStdString(s.error().describe()));
        } else {
          *succeeded = true;
          statusBar()->showMessage(tr("Exported"), 4000);
        }
      });
  if (waitUntilWritten) m_tasks.wait();
  return !waitUntilWritten || *succeeded;
}

bool MainWindow::refusedWhileBusy(const QString& what) {
  if (!m_tasks.busy()) return false;
  showError(what, tr("Wait for the running task to finish (or cancel it) first."));
  return true;
}

bool MainWindow::maybeSaveFirst(const QString& what) {
  document::Document* doc = m_session.document();
  if (!doc || !doc->modified()) return true;
  const auto answer = QMessageBox::warning(this, tr("Unsaved changes"),
                                           tr("The annotation has changes that are not saved. Save them before %1?").arg(what),
                                           QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return save(true);
  (void)doc->discardJournal();  // discarded on purpose: never offered back
  return true;
}

void MainWindow::showError(const QString& what, const QString& why) {
  QMessageBox box(QMessageBox::Critical, what, what, QMessageBox::Ok, this);
  box.setObjectName("ErrorDialog");
  box.setInformativeText(why);
  box.exec();
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!maybeSaveFirst(tr("closing"))) {
    e->ignore();
    return;
  }
  m_tasks.cancel();
  m_tasks.wait();
  saveSettings();
  e->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (e->mimeData()->hasUrls()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  QStringList paths;
  for (const QUrl& url : e->mimeData()->urls()) {
    if (url.isLocalFile()) paths << url.toLocalFile();
  }
  if (!paths.isEmpty()) openFiles(paths);
}

void MainWindow::addRecentFile(const QStringList& paths) {
  QSettings settings;
  QList<QVariant> recent = settings.value("recentFiles").toList();
  const QStringList absolute = [&] {
    QStringList a;
    for (const QString& p : paths) a << QFileInfo(p).absoluteFilePath();
    return a;
  }();
  recent.removeAll(QVariant(absolute));
  recent.prepend(QVariant(absolute));
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue("recentFiles", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  m_recentMenu->clear();
  const QList<QVariant> recent = QSettings().value("recentFiles").toList();
  for (const QVariant& entry : recent) {
    const QStringList paths = entry.toStringList();
    if (paths.isEmpty()) continue;
    QString text = QFileInfo(paths[0]).fileName();
    if (paths.size() > 1) text += tr(" and %1 more").arg(paths.size() - 1);
    QAction* a = m_recentMenu->addAction(text, this, [this, paths] { openFiles(paths); });
    a->setToolTip(paths.join('\n'));
  }
  m_recentMenu->setEnabled(!m_recentMenu->isEmpty());
}

void MainWindow::showShortcuts() {
  // Every action with a shortcut, as the menus show them (F1).
  QDialog dialog(this);
  dialog.setObjectName("ShortcutsDialog");
  dialog.setWindowTitle(tr("Keyboard shortcuts"));
  auto* table = new QTableWidget(0, 2, &dialog);
  table->setHorizontalHeaderLabels({tr("Action"), tr("Shortcut")});
  table->verticalHeader()->hide();
  table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  QList<QAction*> actions = findChildren<QAction*>();
  for (QAction* a : actions) {
    if (a->shortcut().isEmpty() || a->property("labelKey").toBool()) continue;
    const int row = table->rowCount();
    table->insertRow(row);
    table->setItem(row, 0, new QTableWidgetItem(a->text().remove('&').section(' ', 0, 5)));
    table->setItem(row, 1, new QTableWidgetItem(a->shortcut().toString(QKeySequence::NativeText)));
  }
  const int row = table->rowCount();
  table->insertRow(row);
  table->setItem(row, 0, new QTableWidgetItem(tr("Label keys (shown on the groups panel): a new group; Alt: into the last of the label")));
  table->setItem(row, 1, new QTableWidgetItem(tr("1-9, free letters")));
  table->sortItems(0);
  auto* layout = new QVBoxLayout(&dialog);
  layout->addWidget(table);
  dialog.resize(460, 520);
  dialog.exec();
}

void MainWindow::restoreSettings() {
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
  m_splitter->restoreState(settings.value("window/splitter").toByteArray());
  action("panoramasBelow")->setChecked(m_splitter->orientation() == Qt::Vertical);
  m_lastFolder = settings.value("lastFolder").toString();
  DrawSettings draw = m_pointView->settings();
  draw.pointSizePx = settings.value("view/pointSize", draw.pointSizePx).toFloat();
  draw.initialBudget = settings.value("view/pointBudget", static_cast<qulonglong>(draw.initialBudget)).toULongLong();
  draw.frameTargetMs = settings.value("view/frameTargetMs", draw.frameTargetMs).toDouble();
  draw.stillAfterMs = settings.value("view/stillAfterMs", draw.stillAfterMs).toInt();
  m_pointView->setSettings(draw);
  m_brushRadius->setValue(settings.value("selection/brushRadiusPx", m_brushRadius->value()).toInt());
  m_sphereRadius->setValue(settings.value("selection/sphereRadiusM", m_sphereRadius->value()).toDouble());
  action("selectThrough")->setChecked(settings.value("selection/through", false).toBool());
  m_growRanges.colourLow = settings.value("selection/colourLow", m_growRanges.colourLow).toDouble();
  m_growRanges.colourHigh = settings.value("selection/colourHigh", m_growRanges.colourHigh).toDouble();
  m_growRanges.normalLow = settings.value("selection/normalLow", m_growRanges.normalLow).toDouble();
  m_growRanges.normalHigh = settings.value("selection/normalHigh", m_growRanges.normalHigh).toDouble();
  if (const QString labels = settings.value("labelList").toString(); !labels.isEmpty() && QFileInfo::exists(labels)) {
    QTimer::singleShot(0, this, [this, labels] { loadLabelList(labels); });
  }
  if (settings.value("window/geometry").isNull()) {
    resize(1600, 900);
    resizeDocks({m_groupsDock}, {std::clamp(m_groupsPanel->widthForEveryColumn(), 360, 720)}, Qt::Horizontal);
    m_splitter->setSizes({540, 540});  // the 3D view and the panoramas alike
  }
}

void MainWindow::saveSettings() {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  settings.setValue("window/splitter", m_splitter->saveState());
  settings.setValue("lastFolder", m_lastFolder);
  settings.setValue("view/pointSize", m_pointView->settings().pointSizePx);
  settings.setValue("view/pointBudget", static_cast<qulonglong>(m_pointView->settings().initialBudget));
  settings.setValue("view/frameTargetMs", m_pointView->settings().frameTargetMs);
  settings.setValue("view/stillAfterMs", m_pointView->settings().stillAfterMs);
  settings.setValue("selection/brushRadiusPx", m_brushRadius->value());
  settings.setValue("selection/sphereRadiusM", m_sphereRadius->value());
  settings.setValue("selection/through", action("selectThrough")->isChecked());
  settings.setValue("selection/colourLow", m_growRanges.colourLow);
  settings.setValue("selection/colourHigh", m_growRanges.colourHigh);
  settings.setValue("selection/normalLow", m_growRanges.normalLow);
  settings.setValue("selection/normalHigh", m_growRanges.normalHigh);
}

}  // namespace pcan::gui
