#pragma once
// MainWindow: PointCloudAnnotator's one window (thesis 5.6, figure 5.9): the 3D view on the left,
// a tab per panoramic map beside it, the groups panel docked on the right; menus as thesis figure
// 5.10, each frequent action with its shortcut shown; undo and redo with the step's name; long
// work on a worker with progress and Cancel in the status bar; a question before unsaved work is
// discarded and an offer to recover what the journal kept after a crash.
//
// It turns input into calls on the document (through Session) and shows the answers; every rule
// lives in the core.

#include <QMainWindow>
#include <QStringList>
#include <array>
#include <memory>
#include <optional>

#include "document/region_drag.h"
#include "document/screen_drag.h"
#include "document/sphere_drag.h"
#include "gui/app/selection_tools.h"
#include "gui/app/session.h"
#include "gui/panorama/panorama_picture.h"
#include "gui/tasks/task_runner.h"
#include "gui/viewer3d/prepared_cloud.h"

class QAction;
class QActionGroup;
class QLabel;
class QMenu;
class QProgressBar;
class QSlider;
class QSpinBox;
class QDoubleSpinBox;
class QSplitter;
class QTabWidget;
class QToolButton;

namespace pcan::document {
class PlaneDetectionJob;
}

namespace pcan::gui {

class GroupsPanel;
class SegmentationPanel;
class PointView;
class PanoramaPicture;
class PanoramaView;
struct PreparedCloud;

// The thresholds a region growing drag spans, from the seed to the map's diagonal (thesis 5.6.2;
// Settings > Selection settings).
struct GrowRanges {
  double colourLow = 0, colourHigh = 441.6729559300637;  // 255 sqrt 3: black to white
  double normalLow = 0, normalHigh = 90;                 // degrees
};

// What the worker that opens a document makes for the views beside it, so that the window's
// thread only shows it.
struct OpenedDocument {
  core::Result<std::unique_ptr<document::Document>> document;
  std::unique_ptr<PreparedCloud> cloud;
  std::vector<std::unique_ptr<PanoramaPicture>> pictures;
};

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens these inputs (a scan of any format read, PTX files, a packet's PCF or GLF) after asking about unsaved work;
  // the loading runs on a worker. glf/slf: an annotation pair to load onto them.
  void openFiles(const QStringList& paths, const QString& glf = {}, const QString& slf = {});

  [[nodiscard]] Session& session() { return m_session; }
  [[nodiscard]] TaskRunner& tasks() { return m_tasks; }
  [[nodiscard]] PointView& pointView() { return *m_pointView; }
  [[nodiscard]] QTabWidget& panoramaTabs() { return *m_panoramas; }
  [[nodiscard]] PanoramaView* panorama(int index) const;
  [[nodiscard]] GroupsPanel& groupsPanel() { return *m_groupsPanel; }
  [[nodiscard]] SegmentationPanel& segmentationPanel() { return *m_segmentationPanel; }
  [[nodiscard]] QAction* action(const QString& objectName) const;

  // Saving runs on a worker while edits wait (the views keep drawing); `waitUntilWritten` returns
  // when it is done, with whether it worked (closing with unsaved work, tests). Otherwise the
  // answer is whether it started.
  bool save(bool waitUntilWritten = false);
  bool saveAs(const QString& pcf = {}, bool waitUntilWritten = false);
  // The labels exported to `path` in the format its extension names (.ply, .label, .csv, .json),
  // on a worker while edits wait.
  bool exportTo(const QString& path, bool waitUntilWritten = false);
  // Global plane detection over the points nobody has labelled yet, on a worker (edits go on
  // meanwhile); the planes come back as groups, one undo step.
  void detectPlanes();
  // Fits every primitive to the checked groups' points, on a worker; the answer goes to the
  // segmentation panel (issue 15).
  void fitShapes();
  [[nodiscard]] QActionGroup& tools() { return *m_tools; }

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  void buildActions();
  void buildMenus();
  void buildStatusBar();
  void buildAnnotatingKeys();  // labels by key, Enter, Delete (main_window_annotating.cpp)
  void labelKeyPressed(QChar key, bool intoLast);
  // Region growing (main_window_annotating.cpp): the hierarchies built ahead, the drag.
  void prepareRegionGrowing();
  void growPressed(std::size_t map, std::uint32_t pixel, Qt::KeyboardModifiers keys);
  void growDragged(double distance, double diagonal);
  void editSelectionSettings();
  // One click and completion across scans (main_window_objects.cpp), on a worker.
  void oneClick(std::optional<std::uint32_t> seed, Qt::KeyboardModifiers keys);
  void completeAcrossScans();
  void placeSphere(std::optional<std::uint32_t> atPoint, Qt::KeyboardModifiers keys);
  // The segmentation panel's rows (main_window_segmentation.cpp).
  void visualiseFit(std::optional<core::PrimitiveType> type);
  void showFitError(std::optional<core::PrimitiveType> type);
  void acceptFit(core::PrimitiveType type);
  [[nodiscard]] selection::ViewOptions screenOptionsFor(SelectionTool tool) const;
  // The view's screen index for the chosen shape tool, built on a worker while the camera rests.
  void prepareScreenTool();
  void frustumDepthChanged(int permille);  // the frustum's far side, from its near side (0) to its farthest point (1000)
  void resetFrustum();
  // A rectangle, lasso or brush drawn on the 3D view: the selection follows it (ScreenDrag).
  void shapeDrawn(SelectionTool tool, const std::vector<QPointF>& shape, Qt::KeyboardModifiers keys, bool finished);
  void documentReplaced();
  void annotationChanged();
  void updateTitle();
  void updateUndoActions();
  void updateViewToggles(QAction* changed);
  void opened(OpenedDocument opened, const QStringList& paths);
  bool maybeSaveFirst(const QString& what);
  // One task at a time: says so (as `what`) and answers true while one runs.
  bool refusedWhileBusy(const QString& what);
  void showError(const QString& what, const QString& why);
  void addRecentFile(const QStringList& paths);
  void rebuildRecentMenu();
  bool startSave(const QString& saveAsPcf, bool waitUntilWritten);
  void applyPlanes(const std::shared_ptr<document::PlaneDetectionJob>& job);
  void toolChanged();  // the session's tool: its action checked, what it does in the status bar
  void selected(const QString& tool, const core::Result<std::size_t>& answer);  // an error shown
  void setEditsBlocked(bool blocked);
  void exportAs();
  bool runExport(const QString& title, std::function<core::Status(document::Document&)> exportIt,
                 bool waitUntilWritten = false);
  void loadLabelList(const QString& path);
  void editViewSettings();
  void showShortcuts();
  void restoreSettings();
  void saveSettings();

  Session m_session;
  TaskRunner m_tasks;
  PointView* m_pointView = nullptr;
  QTabWidget* m_panoramas = nullptr;
  QSplitter* m_splitter = nullptr;
  GroupsPanel* m_groupsPanel = nullptr;
  QDockWidget* m_groupsDock = nullptr;
  SegmentationPanel* m_segmentationPanel = nullptr;
  QDockWidget* m_segmentationDock = nullptr;
  QMenu* m_recentMenu = nullptr;
  QActionGroup* m_colourModes = nullptr;
  QActionGroup* m_tools = nullptr;
  QLabel* m_taskLabel = nullptr;
  QProgressBar* m_taskProgress = nullptr;
  QToolButton* m_taskCancel = nullptr;
  QLabel* m_cloudLabel = nullptr;
  QLabel* m_toolHint = nullptr;
  QString m_lastFolder;
  GrowRanges m_growRanges;
  std::optional<document::RegionDrag> m_regionDrag;
  std::optional<document::ScreenDrag> m_screenDrag;
  std::optional<document::SphereDrag> m_sphere;
  // The last rectangle, as the thesis's frustum: its depth narrowed by the slider until Reset.
  struct Frustum {
    document::ScreenDrag drag;
    selection::Camera camera;  // the view's when it was drawn
    PixelRectangle edges;
    double nearM = 0, farM = 0;  // of the points inside it
  };
  std::optional<Frustum> m_frustum;
  QSlider* m_frustumDepth = nullptr;
  QToolButton* m_frustumReset = nullptr;
  QSpinBox* m_brushRadius = nullptr;
  QDoubleSpinBox* m_sphereRadius = nullptr;
  std::array<bool, 2> m_growPrepared{};  // per similarity, for the open document
  std::vector<std::unique_ptr<PanoramaPicture>> m_preparedPictures;  // for the tabs documentReplaced makes
};

}  // namespace pcan::gui
