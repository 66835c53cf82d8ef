// bench_scale: the whole headless pipeline on a floor of simulated rooms, about 100 M points by
// default (issue 16), with the time and the process's peak resident memory of every step and the
// memory each structure adds per point. Not a Google Benchmark: each step runs once, in order, as
// a person's session would, and the table goes to docs/performance.md ("Scale").
//
//   bench_scale [--rooms R] [--per-room S] [--rows N] [--cols M] [--dir DIR] [--seed K] [--ply 0|1]
//               [--reuse 0|1] [--packet 0|1] [--clicks N]
//
// R rooms (default 8; simulation/room_scene.h's floor) scanned from S stations each (default 1)
// of N x M pixels (default 2600 x 5200: 108 M pixels, about 100 M points). The simulated scans get
// their normals, then are written to DIR (default /tmp/pcan-scale; 17 GB with the annotated copy)
// as a packet (PCF and one PMF per scan) and as one unstructured binary PLY with normals and
// colour. Part one opens the packet as the window does (Document::open) and builds what every tool
// needs, then asks each tool as the window would (the document layer's drags and one-click),
// detects planes, annotates, saves and reopens; part two (--ply 1, the default) opens the PLY in a fresh document and builds the
// indexes of every tool that works without panoramas: its resident memory per point is issue 16's
// "48 bytes a point" figure. Each tool is asked twice: with a shape as a person might draw it
// over the overview (millions of points), and grown to about 200 000 points, the size of the
// per-move targets at 5 M points. --reuse 1 starts from the files of an earlier run; --packet 0
// leaves part one out. --clicks N (with --reuse 1) only opens the packet, or with --packet 0 the
// PLY, builds the octree and curvature and clicks the first room's table top N times: the
// one-click's spread, or a profile of it. The peak of each step comes from VmHWM, reset before it through
// /proc/self/clear_refs; freed memory is handed back (malloc_trim) before each reading.
#include <malloc.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "core/point_flags.h"
#include "document/document.h"
#include "document/object_click.h"
#include "document/region_drag.h"
#include "document/screen_drag.h"
#include "document/sphere_drag.h"
#include "io/packet/pcf.h"
#include "io/ply/ply_writer.h"
#include "octree_scene.h"
#include "segmentation/plane_detection.h"
#include "selection/overview_camera.h"
#include "selection/screen_selection.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"

namespace {

using namespace pcan;
using Clock = std::chrono::steady_clock;

struct Options {
  int rooms = 8, perRoom = 1;
  std::uint32_t rows = 2600, cols = 5200;
  std::string dir = "/tmp/pcan-scale";
  std::uint64_t seed = 1;
  bool ply = true;
  bool reuse = false;   // the files of an earlier run with the same settings: no simulation
  bool packet = true;   // part one
  int clicks = 0;       // > 0: only open the packet (--packet 0: the PLY), its octree and N one-clicks on the table top
};

// Kibibytes of a /proc/self/status field ("VmHWM", "VmRSS").
double statusKiB(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1));
  }
  return 0;
}

constexpr double kGiB = 1024.0 * 1024.0;  // KiB in a GiB

std::string format(const char* f, double a, double b = 0, double c = 0) {
  char s[256];
  std::snprintf(s, sizeof s, f, a, b, c);
  return s;
}

class Steps {
 public:
  void setPoints(std::size_t n) { m_points = n; }
  // Runs `step`, which returns a note for the table.
  void run(const std::string& name, const std::function<std::string()>& step) {
    malloc_trim(0);
    std::ofstream("/proc/self/clear_refs") << "5";  // the peak restarts from the current RSS
    Row row;
    row.name = name;
    row.before = statusKiB("VmRSS");
    const auto t = Clock::now();
    row.note = step();
    row.seconds = std::chrono::duration<double>(Clock::now() - t).count();
    row.peak = statusKiB("VmHWM");
    malloc_trim(0);
    row.after = statusKiB("VmRSS");
    std::fprintf(stderr, "%s\n", format(row).c_str());
    m_rows.push_back(std::move(row));
  }
  // Per point by the count known at the end (a step may be the one that learns it).
  void print() const {
    std::printf("| step | seconds | peak RSS (GiB) | RSS after (GiB) | added, bytes a point | RSS after, bytes a point | |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---|\n");
    for (const Row& r : m_rows) std::printf("%s\n", format(r).c_str());
  }

 private:
  struct Row {
    std::string name, note;
    double seconds = 0, before = 0, peak = 0, after = 0;  // KiB but seconds
  };
  [[nodiscard]] std::string format(const Row& r) const {
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.2f | %+.1f | %.1f | %s |", r.name.c_str(), r.seconds,
                  r.peak / kGiB, r.after / kGiB, perPoint(r.after - r.before), perPoint(r.after), r.note.c_str());
    return line;
  }
  [[nodiscard]] double perPoint(double kib) const {
    return m_points ? kib * 1024.0 / static_cast<double>(m_points) : 0;
  }
  std::size_t m_points = 0;
  std::vector<Row> m_rows;
};

std::uint32_t g_floorPoint = 0;  // the one-click's and the sphere's point, found in part one

double ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

// Median and worst of `moves` timed calls of move(k).
std::string perMove(int moves, const std::function<void(int)>& move) {
  std::vector<double> t;
  for (int k = 0; k < moves; ++k) {
    const auto start = Clock::now();
    move(k);
    t.push_back(ms(start));
  }
  std::sort(t.begin(), t.end());
  return format("per move: median %.1f ms, worst %.1f ms", t[t.size() / 2], t.back());
}

// A one-click on a smooth surface as the window runs it: on a thread of its own
// (gui/tasks/task_runner.cpp starts one a job), so nothing a thread keeps helps the next click.
core::Result<std::vector<std::uint32_t>> clickOnNewThread(document::IndexCache& indexes, std::uint32_t seed) {
  std::optional<core::Result<std::vector<std::uint32_t>>> r;
  std::thread([&] { r.emplace(document::objectAt(indexes, seed, document::OneClick::SmoothSurface)); }).join();
  return std::move(*r);
}

// A valid pixel of map 0 a little below its horizon, near a third of its width: the floor of the
// first room, the seed of the region drag and the one-click.
std::uint32_t floorPixel(const core::PanoramicMap& m) {
  for (std::uint32_t row = m.rows * 3 / 4; row < m.rows; ++row) {
    const std::uint32_t pixel = row * m.cols + m.cols / 3;
    if (m.pointIndex[pixel] >= 0) return pixel;
  }
  return 0;
}

// The first room's table top, near its centre (global frame): the one-click of an object.
Eigen::Vector3d tableTop(std::uint64_t seed) {
  const simulation::Scene room = simulation::makeFurnishedRoom(seed);
  for (const simulation::SceneSurface& s : room.surfaces()) {
    const auto* patch = std::get_if<simulation::PlanarPatch>(&s.shape);
    if (s.className != "table" || !patch || patch->u.cross(patch->v).z() < 0.9 || patch->areas.empty()) continue;
    const simulation::Rect& r = patch->areas[0];
    return patch->origin + patch->u * (r.u0 + r.u1) / 2 + patch->v * (r.v0 + r.v1) / 2;
  }
  return Eigen::Vector3d::Zero();
}

std::uint64_t g_seed = 1;

// Each tool again with a shape of about 200 000 points (grown by bisection, untimed), the size of
// issue 4's targets at 5 M points, and a one-click on an object (the first room's table top).
void toolsAt200k(Steps& steps, document::Document& doc, const selection::Camera& camera,
                 const selection::ViewOptions& visible, const selection::ViewOptions& through, std::uint32_t floorPoint) {
  constexpr std::size_t kTarget = 200'000;
  document::IndexCache& indexes = doc.indexes();
  const core::Dataset& d = doc.dataset();
  const double cx = camera.width / 2.0, cy = camera.height / 2.0;
  steps.run("rectangle of 200 k points (every depth), 20 moves", [&] {
    // Sized by the one-shot rectangle, as the drag asks it: no index of every point in view.
    const std::shared_ptr<const spatial::Octree> octree = indexes.octree();
    selection::ScreenOptions options;
    static_cast<selection::ViewOptions&>(options) = through;
    const double half = 300 * bench::bisectScale(kTarget, [&](double k) {
      auto r = selection::selectRectangle(camera, d.cloud, *octree, cx - 300 * k, cy - 300 * k, cx + 300 * k,
                                          cy + 300 * k, options);
      return r ? r.value().ids.size() : std::size_t{0};
    });
    auto drag = document::ScreenDrag::start(doc, camera, through, selection::CombineMode::Replace);
    if (!drag) return drag.error().describe();
    const std::string note = perMove(20, [&](int k) {
      const double h = half * (0.9 + 0.01 * k);
      drag.value().rectangle(cx - h, cy - h, cx + h, cy + h);
    });
    return note + ", " + std::to_string(drag.value().answer().ids.size()) + " points";
  });
  steps.run("lasso of 200 k points (visible), 20 moves", [&] {
    auto index = indexes.screenIndex(camera, visible);
    if (!index) return index.error().describe();
    const auto polygon = [&](double radius) {
      std::vector<Eigen::Vector2d> p;
      for (int i = 0; i < 16; ++i) p.emplace_back(cx + radius * std::cos(0.3927 * i), cy + radius * std::sin(0.3927 * i));
      return p;
    };
    const double radius = 400 * bench::bisectScale(kTarget, [&](double k) { return index.value()->lasso(polygon(400 * k)).ids.size(); });
    auto drag = document::ScreenDrag::start(doc, camera, visible, selection::CombineMode::Replace);
    if (!drag) return drag.error().describe();
    const std::string note = perMove(20, [&](int k) { drag.value().lasso(polygon(radius * (0.9 + 0.01 * k))); });
    return note + ", " + std::to_string(drag.value().answer().ids.size()) + " points";
  });
  steps.run("sphere of 200 k points, 20 moves of 1 cm", [&] {
    const Eigen::Vector3d at = d.cloud.globalPosition(floorPoint);
    document::SphereDrag sphere(doc, at, 0.01, selection::CombineMode::Replace);
    const double radius = 0.5 * bench::bisectScale(kTarget, [&](double k) {
      sphere.setRadius(0.5 * k);
      return sphere.inside();
    });
    sphere.setRadius(radius);
    const std::string note = perMove(20, [&](int k) { sphere.moveTo(at + Eigen::Vector3d(0.01 * k, 0, 0)); });
    return note + format(", %.0f mm radius, ", radius * 1e3) + std::to_string(sphere.inside()) + " points";
  });
  if (!d.maps.empty()) {
    steps.run("region grow of 200 k pixels by colour, 20 drag steps", [&] {
      auto drag = document::RegionDrag::start(doc, 0, floorPixel(d.maps[0]), selection::Similarity::Colour,
                                              selection::CombineMode::Replace);
      if (!drag) return drag.error().describe();
      const double threshold = 60 * bench::bisectScale(kTarget, [&](double k) {
        drag.value().dragTo(60 * k);
        return drag.value().regionPixels();
      });
      // A step costs the pixels it adds or takes away: how many steps changed none, and the most
      // one changed (the floor's colour regions merge in jumps).
      std::size_t unchanged = 0, largest = 0;
      const std::string note = perMove(20, [&](int k) {
        const std::size_t before = drag.value().regionPixels();
        drag.value().dragTo(threshold * (0.9 + 0.01 * k));
        const std::size_t after = drag.value().regionPixels();
        const std::size_t changed = after > before ? after - before : before - after;
        unchanged += changed == 0 ? 1 : 0;
        largest = std::max(largest, changed);
      });
      return note + format(", threshold %.1f, ", threshold) + std::to_string(drag.value().regionPixels()) +
             " pixels; " + std::to_string(unchanged) + " steps changed none, the largest change " +
             std::to_string(largest) + " pixels";
    });
  }
  steps.run("one click, smooth surface (the first room's table top)", [&] {
    const Eigen::Vector3f local = (tableTop(g_seed) - d.cloud.origin).cast<float>();
    const auto near = indexes.octree()->knn(local, 1);
    if (near.empty()) return std::string("no point");
    const auto t = Clock::now();
    auto r = clickOnNewThread(indexes, near[0].id);
    const double took = ms(t);
    return r ? format("%.0f ms, ", took) + std::to_string(r.value().size()) + " points" : r.error().describe();
  });
}

// What every session does on an open document: the indexes, then each tool.
void indexesAndTools(Steps& steps, document::Document& doc, bool panoramas) {
  document::IndexCache& indexes = doc.indexes();
  const core::Dataset& d = doc.dataset();
  steps.run("octree", [&] { return indexes.octree() ? "" : "failed"; });
  steps.run("curvature for one-click", [&] {
    const bool own = d.cloud.hasCurvature();
    auto c = indexes.curvature();
    return !c ? c.error().describe() : own ? std::string("the file's") : std::string("estimated: the file has none");
  });
  steps.run("the one-click's bitmap (written ahead as IndexCache::prepare does)", [&] {
    core::preparePointFlags(d.cloud.pointCount(), 1);
    return "";
  });
  if (panoramas) {
    steps.run("region hierarchy of every map, colour", [&] {
      for (std::size_t m = 0; m < d.maps.size(); ++m) (void)indexes.regionHierarchy(m, selection::Similarity::Colour);
      return std::to_string(d.maps.size()) + " maps";
    });
  }
  const selection::Overview overview = selection::overviewCamera(d, 1280, 720);
  selection::ViewOptions visible;
  if (overview.maxZ) visible.cutAboveZ = *overview.maxZ - d.cloud.origin.z();
  selection::ViewOptions through = visible;
  through.visibleOnly = false;
  steps.run("screen index of the overview, visible only (1280 x 720)", [&] {
    auto i = indexes.screenIndex(overview.camera, visible);
    return i ? std::to_string(i.value()->binnedCount()) + " points visible" : i.error().describe();
  });
  steps.run("rectangle (every depth), 20 moves", [&] {
    auto drag = document::ScreenDrag::start(doc, overview.camera, through, selection::CombineMode::Replace);
    if (!drag) return drag.error().describe();
    const std::string note = perMove(20, [&](int k) { drag.value().rectangle(540 - 5.0 * k, 300 - 3.0 * k, 740 + 5.0 * k, 420 + 3.0 * k); });
    return note + ", " + std::to_string(drag.value().answer().ids.size()) + " points (the octree's frustum projected each move)";
  });
  steps.run("lasso (visible), 20 moves", [&] {
    auto drag = document::ScreenDrag::start(doc, overview.camera, visible, selection::CombineMode::Replace);
    if (!drag) return drag.error().describe();
    std::vector<Eigen::Vector2d> polygon;
    const std::string note = perMove(20, [&](int k) {
      polygon.emplace_back(640 + 200 * std::cos(0.3 * k), 360 + 150 * std::sin(0.3 * k));
      drag.value().lasso(polygon);
    });
    return note + ", " + std::to_string(drag.value().answer().ids.size()) + " points";
  });
  const core::PanoramicMap* firstMap = d.maps.empty() ? nullptr : &d.maps[0];
  // Without panoramas (the PLY), the point the first map's floor pixel held: the same one, since
  // the PLY was written from the same cloud in the same order.
  const std::uint32_t seedPoint = firstMap ? static_cast<std::uint32_t>(firstMap->pointIndex[floorPixel(*firstMap)]) : g_floorPoint;
  g_floorPoint = seedPoint;
  steps.run("sphere of 0.5 m, 20 moves of 5 cm", [&] {
    const Eigen::Vector3d at = d.cloud.globalPosition(seedPoint);
    document::SphereDrag sphere(doc, at, 0.5, selection::CombineMode::Replace);
    const std::string note = perMove(20, [&](int k) { sphere.moveTo(at + Eigen::Vector3d(0.05 * k, 0, 0)); });
    return note + ", " + std::to_string(sphere.inside()) + " points";
  });
  if (firstMap) {
    steps.run("region grow by colour on map 0, press and 20 drag steps", [&] {
      const auto press = Clock::now();
      auto drag = document::RegionDrag::start(doc, 0, floorPixel(*firstMap), selection::Similarity::Colour,
                                              selection::CombineMode::Replace);
      if (!drag) return drag.error().describe();
      const double pressMs = ms(press);
      const std::string note = perMove(20, [&](int k) { drag.value().dragTo(2.0 + 2.0 * k); });
      return format("press %.1f ms, ", pressMs) + note + ", " + std::to_string(drag.value().regionPixels()) + " pixels";
    });
  }
  steps.run("one click, smooth surface (the first room's floor)", [&] {
    auto r = clickOnNewThread(indexes, seedPoint);
    return r ? std::to_string(r.value().size()) + " points" : r.error().describe();
  });
  toolsAt200k(steps, doc, overview.camera, visible, through, seedPoint);
}

// Opens `path` as the window does (its normals, which every file here holds, kept), journals in
// DIR/state; the note says how fast.
std::string openDocument(const std::string& path, const std::string& dir, std::unique_ptr<document::Document>& doc) {
  document::OpenOptions open;
  open.stateFolder = (std::filesystem::path(dir) / "state").string();
  const auto t = Clock::now();
  auto r = document::Document::open({path}, open);
  if (!r) return r.error().describe();
  doc = std::move(r).value();
  return format("%.0f MB/s", static_cast<double>(std::filesystem::file_size(path)) / 1e3 / ms(t));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--rooms") o.rooms = std::max(1, std::stoi(value));
    else if (flag == "--per-room") o.perRoom = std::max(1, std::stoi(value));
    else if (flag == "--rows") o.rows = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--cols") o.cols = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--dir") o.dir = value;
    else if (flag == "--seed") o.seed = std::stoull(value);
    else if (flag == "--ply") o.ply = value != "0";
    else if (flag == "--reuse") o.reuse = value != "0";
    else if (flag == "--packet") o.packet = value != "0";
    else if (flag == "--clicks") o.clicks = std::max(0, std::stoi(value));
    else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  namespace fs = std::filesystem;
  fs::create_directories(o.dir);
  const std::string pcf = (fs::path(o.dir) / "floor.pcf").string(), ply = (fs::path(o.dir) / "floor.ply").string();
  const std::string annotated = (fs::path(o.dir) / "annotated.pcf").string();
  Steps steps;
  std::size_t points = 0;
  g_seed = o.seed;
  if (!o.reuse || !fs::exists(pcf) || (o.ply && !fs::exists(ply))) {
    core::Dataset d;
    steps.run("simulate the floor (in memory)", [&] {
      simulation::ScanSettings s;
      s.rows = o.rows;
      s.cols = o.cols;
      auto sim = simulation::simulateScans(simulation::makeFloorOfRooms(o.rooms, o.seed),
                                           simulation::floorOfRoomsScanners(o.rooms, o.perRoom, o.seed), s);
      if (!sim) return sim.error().describe();
      d = std::move(sim.value().dataset);
      points = d.cloud.pointCount();
      steps.setPoints(points);
      return std::to_string(points) + " points, " + std::to_string(d.maps.size()) + " scans";
    });
    steps.run("normals", [&] {
      auto r = spatial::estimateNormals(d, spatial::NormalOptions{});
      return r ? std::string() : r.error().describe();
    });
    steps.run("write the packet", [&] {
      auto s = io::writePacket(pcf, d);
      return s ? format("%.2f GB", static_cast<double>(fs::file_size(pcf)) / 1e9) : s.error().describe();
    });
    if (o.ply) {
      steps.run("write the PLY (positions, normals, colours)", [&] {
        // What a scan exported from another program holds: 27 bytes a point. The packet keeps the
        // rest (each point's scan, row and column, intensity, curvature); the PLY does not.
        for (auto* a : {&d.cloud.intensity, &d.cloud.curvature}) core::Array<float>().swap(*a);
        core::Array<std::uint16_t>().swap(d.cloud.scanIndex);
        for (auto* a : {&d.cloud.row, &d.cloud.col}) core::Array<std::uint32_t>().swap(*a);
        auto s = io::writePly(ply, d.cloud);
        return s ? format("%.2f GB", static_cast<double>(fs::file_size(ply)) / 1e9) : s.error().describe();
      });
    }
  }
  if (o.clicks > 0) {  // the one-click alone, repeated: its spread, or a profile of it
    std::unique_ptr<document::Document> doc;
    if (o.packet) {
      steps.run("open the packet (Document::open)", [&] { return openDocument(pcf, o.dir, doc); });
    } else {  // the PLY: no maps, its curvature estimated first (about 100 s)
      steps.run("open the PLY (unstructured, normals and colour)", [&] { return openDocument(ply, o.dir, doc); });
    }
    if (!doc) {
      steps.print();
      return 1;
    }
    steps.setPoints(points = doc->dataset().cloud.pointCount());
    document::IndexCache& indexes = doc->indexes();
    steps.run("octree", [&] { return indexes.octree() ? "" : "failed"; });
    steps.run("curvature for one-click", [&] { return indexes.curvature() ? "" : "failed"; });
    steps.run("the one-click's bitmap (written ahead as IndexCache::prepare does)", [&] {
      core::preparePointFlags(doc->dataset().cloud.pointCount(), 1);
      return "";
    });
    steps.run("one click, smooth surface (the first room's table top), " + std::to_string(o.clicks) + " times", [&] {
      const Eigen::Vector3f local = (tableTop(g_seed) - doc->dataset().cloud.origin).cast<float>();
      const auto near = indexes.octree()->knn(local, 1);
      if (near.empty()) return std::string("no point");
      std::size_t size = 0;
      const std::string note = perMove(o.clicks, [&](int) {
        auto r = clickOnNewThread(indexes, near[0].id);
        size = r ? r.value().size() : 0;
      });
      return note + ", " + std::to_string(size) + " points";
    });
    steps.print();
    return 0;
  }
  if (o.packet) {
    std::unique_ptr<document::Document> doc;
    steps.run("open the packet (Document::open)", [&] { return openDocument(pcf, o.dir, doc); });
    if (doc && points == 0) {  // --reuse
      points = doc->dataset().cloud.pointCount();
      steps.setPoints(points);
    }
    if (!doc) {
      steps.print();
      return 1;
    }
    indexesAndTools(steps, *doc, true);
    steps.run("plane detection (every point)", [&] {
      auto r = segmentation::detectPlanes(doc->dataset().cloud, {});
      return r ? std::to_string(r.value().planes.size()) + " planes" : r.error().describe();
    });
    steps.run("annotate (the selection a group) and save as a packet", [&] {
      auto g = doc->addSelectionAsNewInstance("floor");
      if (!g) return g.error().describe();
      auto s = doc->saveAs(annotated);
      return s ? std::string() : s.error().describe();
    });
    steps.run("close", [&] {
      doc.reset();
      return std::string();
    });
    steps.run("reopen the annotated packet", [&] {
      std::string note = openDocument(annotated, o.dir, doc);
      if (doc) note += ", " + std::to_string(doc->annotation().groups().size()) + " group";
      doc.reset();
      return note;
    });
  }
  if (o.ply) {
    std::unique_ptr<document::Document> doc;
    steps.run("open the PLY (unstructured, normals and colour)", [&] { return openDocument(ply, o.dir, doc); });
    if (doc && points == 0) {  // --reuse --packet 0
      points = doc->dataset().cloud.pointCount();
      steps.setPoints(points);
    }
    if (doc) indexesAndTools(steps, *doc, false);
  }
  std::printf("%zu points (%d rooms, %d scans of %u x %u)\n\n", points, o.rooms, o.rooms * o.perRoom, o.rows, o.cols);
  steps.print();
  return 0;
}
