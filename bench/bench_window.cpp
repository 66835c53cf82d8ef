// The window's speed (issue 14), under Xvfb with Mesa's software OpenGL (llvmpipe): the time from
// opening a scan to the first drawn frame, the longest stall of the window's thread while it loads
// (and apart, while the empty window first draws)
// and while planes are detected (a 5 ms timer records the gaps between its ticks), a moving frame
// and its point budget, the time a still camera takes to draw every point, one frame of every
// point, the process's peak memory against the dataset's own bytes, and (issue 15) the time from
// a mouse move of a selection tool to the frame that shows its selection.
//
//   tests/gui/under-x build/bin/bench_window [--benchmark_...]
// PCAN_WINDOW_FILES: the files to open, space-separated (default: the sample room's three PTX
// scans in build/sample-room/, which scripts/run writes).

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <QApplication>
#include <QMouseEvent>
#include <QElapsedTimer>
#include <QStringList>
#include <QTimer>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QStandardPaths>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset_summary.h"
#include "document/document_paths.h"
#include "gui/app/application.h"
#include "gui/app/main_window.h"
#include "gui/panorama/panorama_view.h"
#include "gui/viewer3d/point_view.h"

using namespace pcan;

namespace {

QStringList inputFiles() {
  if (const char* env = std::getenv("PCAN_WINDOW_FILES")) return QString(env).split(' ', Qt::SkipEmptyParts);
  QStringList files;
  for (const QString& f : QDir("build/sample-room").entryList({"scan_*.ptx"}, QDir::Files, QDir::Name)) {
    files << "build/sample-room/" + f;
  }
  return files;
}

// The longest gap between ticks of a 5 ms timer on the window's thread, while it runs.
class StallMeter {
 public:
  StallMeter() {
    m_timer.setInterval(5);
    QObject::connect(&m_timer, &QTimer::timeout, [this] {
      const qint64 now = m_clock.nsecsElapsed();
      m_worst = std::max(m_worst, static_cast<double>(now - m_last) / 1e6);
      m_last = now;
    });
  }
  void start() {
    m_worst = 0;
    m_clock.start();
    m_last = 0;
    m_timer.start();
  }
  double stopMs() {
    m_timer.stop();
    return m_worst;
  }

 private:
  QTimer m_timer;
  QElapsedTimer m_clock;
  qint64 m_last = 0;
  double m_worst = 0;
};

// What the process holds now (VmRSS), against the peak it has held.
double rssGiB() {
  QFile status("/proc/self/status");
  if (!status.open(QIODevice::ReadOnly)) return 0;
  for (const QByteArray& line : status.readAll().split('\n')) {
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ')[0].toDouble() / (1024.0 * 1024.0);
  }
  return 0;
}

double peakRssGiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / (1024.0 * 1024.0);
}

std::unique_ptr<gui::MainWindow> g_window;

void waitUntil(const std::function<bool()>& done) {
  while (!done()) QApplication::processEvents(QEventLoop::AllEvents, 5);
}

// Asks the view for a frame and waits until it has drawn one (QWidget::repaint does not paint a
// QOpenGLWidget at once in every window state, so the frame is awaited, not assumed).
void drawOneFrame(gui::PointView& view) {
  int frames = 0;
  auto c = QObject::connect(&view, &gui::PointView::frameDrawn, [&](double, std::size_t, bool) { ++frames; });
  view.update();
  waitUntil([&] { return frames > 0; });
  QObject::disconnect(c);
}

// With PCAN_BENCH_SHOTS=DIR, the view as a benchmark left it, there (to look at a moving frame).
void saveShot(gui::PointView& view, const char* name) {
  if (const char* dir = std::getenv("PCAN_BENCH_SHOTS")) view.grabFramebuffer().save(QDir(dir).filePath(name));
}

// The benchmarks after the first run on the window it opened.
bool skippedWithNothingOpen(benchmark::State& state) {
  if (g_window && g_window->session().document()) return false;
  state.SkipWithError("nothing open");
  return true;
}

void BM_OpenToFirstFrame(benchmark::State& state) {
  const QStringList files = inputFiles();
  if (files.isEmpty()) {
    state.SkipWithError("no input: run scripts/run once (it writes build/sample-room) or set PCAN_WINDOW_FILES");
    return;
  }
  // A run killed part way leaves the scan's journal behind: the window would wait on its offer
  // to recover (the planes) for ever.
  std::vector<std::string> absolute;
  for (const QString& f : files) absolute.push_back(QFileInfo(f).absoluteFilePath().toStdString());
  const QString journal = QString::fromStdString(document::journalPathFor(absolute, document::defaultStateFolder()));
  if (QFile::exists(journal) && QFile::remove(journal)) {
    std::fprintf(stderr, "removed %s, which an earlier run left\n", qPrintable(journal));
  }
  for (auto _ : state) {
    g_window = std::make_unique<gui::MainWindow>();
    g_window->resize(1600, 900);
    StallMeter stalls;
    bool drawn = false, exposed = false;
    // Disconnected below: it refers to this loop's locals, and the window outlives them.
    const auto watching = QObject::connect(&g_window->pointView(), &gui::PointView::frameDrawn,
                                           [&](double, std::size_t points, bool) {
                                             exposed = true;
                                             drawn |= points > 0;
                                           });
    // The window's own first frame (its OpenGL context and first swap, about 150 ms under
    // llvmpipe) is timed apart: the stall of the open is measured from the open.
    QElapsedTimer clock;
    clock.start();
    stalls.start();
    g_window->show();
    waitUntil([&] { return g_window->isVisible() && exposed; });
    state.counters["empty_window_stall_ms"] = stalls.stopMs();
    state.counters["empty_window_rss_GiB"] = rssGiB();  // Qt's and OpenGL's own share
    clock.start();
    stalls.start();
    g_window->openFiles(files);
    waitUntil([&] { return g_window->session().document() && drawn; });
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
    state.counters["load_stall_ms"] = stalls.stopMs();
    QObject::disconnect(watching);
    saveShot(g_window->pointView(), "first.png");
  }
  const core::PointCloud& cloud = g_window->session().document()->dataset().cloud;
  state.counters["points"] = static_cast<double>(cloud.pointCount());
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  state.counters["dataset_GiB"] = static_cast<double>(cloud.memoryBytes()) / kGiB;
  // With its panoramic maps (their colours, intensities and pixel-to-point links).
  state.counters["dataset_maps_GiB"] =
      static_cast<double>(core::summarize(g_window->session().document()->dataset()).memoryBytes) / kGiB;
  state.counters["peak_rss_GiB"] = peakRssGiB();
}
BENCHMARK(BM_OpenToFirstFrame)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

// From the first frame to every point on the GPU and in view drawn, the camera still: the
// process's peak memory then is the window's whole cost of showing the cloud (software OpenGL
// keeps its buffers in the process). Filter it out to detect planes while the cloud goes up.
void BM_FirstFrameToEveryPointUp(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  gui::PointView& view = g_window->pointView();
  for (auto _ : state) {
    QElapsedTimer clock;
    clock.start();
    StallMeter stalls;
    stalls.start();
    waitUntil([&] { return view.complete(); });
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
    state.counters["stall_ms"] = stalls.stopMs();
  }
  state.counters["peak_rss_GiB"] = peakRssGiB();
  state.counters["rss_GiB"] = rssGiB();
}
BENCHMARK(BM_FirstFrameToEveryPointUp)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_DetectPlanesStall(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  for (auto _ : state) {
    StallMeter stalls;
    bool finished = false;
    auto connection = QObject::connect(&g_window->tasks(), &gui::TaskRunner::finished, [&] { finished = true; });
    QElapsedTimer clock;
    clock.start();
    stalls.start();
    g_window->detectPlanes();
    // Detected, then applied by a second job that the first one's end starts.
    waitUntil([&] { return finished && !g_window->tasks().busy(); });
    QApplication::processEvents();  // the planes drawn
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
    state.counters["stall_ms"] = stalls.stopMs();
    QObject::disconnect(connection);
  }
  state.counters["groups"] = static_cast<double>(g_window->session().document()->annotation().groups().size());
}
BENCHMARK(BM_DetectPlanesStall)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

// A frame while the camera orbits: the budget follows the frame time toward its target.
void BM_MovingFrame(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  gui::PointView& view = g_window->pointView();
  for (int warm = 0; warm < 20; ++warm) {  // the budget settles
    view.orbit(4, 0);
    drawOneFrame(view);
  }
  for (auto _ : state) {
    view.orbit(4, 0);
    drawOneFrame(view);
    state.SetIterationTime(view.lastFrameMs() / 1e3);
  }
  state.counters["budget_points"] = static_cast<double>(view.budget());
  saveShot(view, "moving.png");
}
BENCHMARK(BM_MovingFrame)->Iterations(60)->UseManualTime()->Unit(benchmark::kMillisecond);

// From the camera's stop to every point drawn (the still frames add a budget each).
void BM_StillToComplete(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  gui::PointView& view = g_window->pointView();
  for (auto _ : state) {
    view.orbit(4, 0);
    drawOneFrame(view);
    QElapsedTimer clock;
    clock.start();
    waitUntil([&] { return view.complete(); });
    state.SetIterationTime(static_cast<double>(clock.nsecsElapsed()) / 1e9);
  }
  saveShot(view, "still.png");
}
BENCHMARK(BM_StillToComplete)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

// One frame of every point (what a view without a level of detail draws every frame).
void BM_FrameOfEveryPoint(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  gui::PointView& view = g_window->pointView();
  for (auto _ : state) {
    view.drawEverythingNextFrame();
    drawOneFrame(view);
    state.SetIterationTime(view.lastFrameMs() / 1e3);
  }
  state.counters["peak_rss_GiB"] = peakRssGiB();
}
BENCHMARK(BM_FrameOfEveryPoint)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

// From a mouse move to the frame of the 3D view that shows the selection it made (issue 15: within
// two frames of 50 ms), for the rectangle, the lasso, the sphere (moved by Alt+Ctrl drag) and
// region growing on the first panorama: the time the move's event took (the selection, its
// upload) and then until the view's next frame. The press that starts each (the rectangle's and
// the lasso's build the view's screen index) is reported apart.
struct MoveLatency {
  std::vector<double> eventMs, frameMs;
};

template <typename Target>
void send(Target* target, QEvent::Type type, QPointF at, Qt::MouseButtons buttons, Qt::KeyboardModifiers keys) {
  QMouseEvent e(type, at, at, type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons, keys);
  QCoreApplication::sendEvent(target, &e);
}

template <typename Target>
MoveLatency dragLatency(gui::PointView& view, Target* target, const std::vector<QPointF>& path, Qt::KeyboardModifiers keys,
                        double& pressMs) {
  MoveLatency m;
  QElapsedTimer clock;
  clock.start();
  send(target, QEvent::MouseButtonPress, path.front(), Qt::LeftButton, keys);
  pressMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
  drawOneFrame(view);
  for (std::size_t k = 1; k < path.size(); ++k) {
    int frames = 0;
    auto c = QObject::connect(&view, &gui::PointView::frameDrawn, [&](double, std::size_t, bool) { ++frames; });
    clock.restart();
    send(target, QEvent::MouseMove, path[k], Qt::LeftButton, keys);
    m.eventMs.push_back(static_cast<double>(clock.nsecsElapsed()) / 1e6);
    view.update();
    waitUntil([&] { return frames > 0; });
    m.frameMs.push_back(static_cast<double>(clock.nsecsElapsed()) / 1e6);
    QObject::disconnect(c);
  }
  send(target, QEvent::MouseButtonRelease, path.back(), Qt::NoButton, keys);
  return m;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

void reportLatency(benchmark::State& state, const MoveLatency& m, double pressMs) {
  state.counters["press_ms"] = pressMs;
  state.counters["event_median_ms"] = percentile(m.eventMs, 0.5);
  state.counters["to_frame_median_ms"] = percentile(m.frameMs, 0.5);
  state.counters["to_frame_p90_ms"] = percentile(m.frameMs, 0.9);
  state.counters["to_frame_max_ms"] = percentile(m.frameMs, 1.0);
  state.counters["selected"] = static_cast<double>(g_window->session().document()->selection().points.size());
}

enum class LatencyTool { Rectangle, Lasso, Sphere, Region };

void BM_SelectionLatency(benchmark::State& state) {
  if (skippedWithNothingOpen(state)) return;
  const auto tool = static_cast<LatencyTool>(state.range(0));
  gui::MainWindow& w = *g_window;
  gui::PointView& view = w.pointView();
  view.fitView();
  waitUntil([&] { return view.complete(); });
  const QPointF centre(view.width() / 2.0, view.height() / 2.0);
  // A person chooses the tool, then brings the mouse to where the shape starts: the window builds
  // what the tool needs meanwhile (the view's screen index: about 0.15 s at 5.8 M points).
  const auto choose = [&](gui::SelectionTool t) {
    w.session().setTool(t);
    QElapsedTimer idle;
    idle.start();
    waitUntil([&] { return idle.elapsed() >= 600; });
  };
  for (auto _ : state) {
    MoveLatency m;
    double pressMs = 0;
    std::vector<QPointF> path;
    switch (tool) {
      case LatencyTool::Rectangle:
        choose(gui::SelectionTool::Rectangle);
        for (int k = 0; k < 40; ++k) path.push_back(centre - QPointF(100, 80) + QPointF(5.0 * k, 4.0 * k));
        m = dragLatency(view, &view, path, {}, pressMs);
        break;
      case LatencyTool::Lasso:
        choose(gui::SelectionTool::Lasso);
        for (int k = 0; k < 40; ++k) {
          const double a = 2 * 3.14159265 * k / 40;
          path.push_back(centre + QPointF(120 * std::cos(a), 90 * std::sin(a)));
        }
        m = dragLatency(view, &view, path, {}, pressMs);
        break;
      case LatencyTool::Sphere: {
        choose(gui::SelectionTool::Sphere);
        send(&view, QEvent::MouseButtonPress, centre, Qt::LeftButton, {});
        send(&view, QEvent::MouseButtonRelease, centre, Qt::NoButton, {});  // places it
        for (int k = 0; k < 40; ++k) path.push_back(centre + QPointF(3.0 * k, 0));
        m = dragLatency(view, &view, path, Qt::AltModifier | Qt::ControlModifier, pressMs);
        break;
      }
      case LatencyTool::Region: {
        choose(gui::SelectionTool::GrowColour);
        w.panoramaTabs().setCurrentIndex(0);
        gui::PanoramaView* pano = w.panorama(0);
        if (!pano) {
          state.SkipWithError("no panorama");
          return;
        }
        QApplication::processEvents();
        // A floor pixel a third of the way across, near the bottom of the picture.
        const QPointF seed(pano->width() / 3.0, pano->height() / 2.0 + pano->picture().height() * pano->scale() * 0.4);
        for (int k = 0; k < 40; ++k) path.push_back(seed + QPointF(2.0 * k, 0));
        m = dragLatency(view, pano, path, {}, pressMs);
        break;
      }
    }
    state.SetIterationTime(percentile(m.frameMs, 0.5) / 1e3);
    reportLatency(state, m, pressMs);
    g_window->session().document()->clearSelection();
  }
  w.session().setTool(gui::SelectionTool::Camera);
}
BENCHMARK(BM_SelectionLatency)
    ->ArgName("tool")
    ->Arg(static_cast<int>(LatencyTool::Rectangle))
    ->Arg(static_cast<int>(LatencyTool::Lasso))
    ->Arg(static_cast<int>(LatencyTool::Sphere))
    ->Arg(static_cast<int>(LatencyTool::Region))
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// With PCAN_SLOW_EVENTS_MS set, every event the window's thread took longer than that over is
// written to stderr with its receiver: where a stall comes from.
class TimedApplication : public QApplication {
 public:
  TimedApplication(int& argc, char** argv) : QApplication(argc, argv) {
    if (const char* env = std::getenv("PCAN_SLOW_EVENTS_MS")) m_slowMs = std::atof(env);
  }
  bool notify(QObject* receiver, QEvent* event) override {
    if (m_slowMs <= 0) return QApplication::notify(receiver, event);
    QElapsedTimer clock;
    clock.start();
    const int type = event->type();
    ++m_depth;
    const bool handled = QApplication::notify(receiver, event);
    --m_depth;
    const double ms = static_cast<double>(clock.nsecsElapsed()) / 1e6;
    if (ms >= m_slowMs) {
      std::fprintf(stderr, "slow event: %7.1f ms depth %d type %d %s '%s'\n", ms, m_depth, type,
                   receiver->metaObject()->className(), qPrintable(receiver->objectName()));
    }
    return handled;
  }

 private:
  double m_slowMs = 0;
  int m_depth = 0;
};

}  // namespace

int main(int argc, char** argv) {
  gui::prepareApplication();
  QStandardPaths::setTestModeEnabled(true);  // the window's settings of a benchmark, not the user's
  TimedApplication app(argc, argv);
  gui::nameApplication();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  // The planes detected are not kept: no journal is left to offer them back next time.
  if (g_window && g_window->session().document()) (void)g_window->session().document()->discardJournal();
  g_window.reset();
  return 0;
}
