// bench_selection: the selection tools at the sizes issue 4 names. Region growing on a simulated
// 2 578 x 1 068 panorama (the thesis's map size): the map's hierarchy, the first pass from a seed
// on the floor by colour and by normal, and a threshold change after it.
// Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "octree_scene.h"
#include "selection/cluster_selection.h"
#include "selection/object_selection.h"
#include "selection/region_growing.h"
#include "selection/screen_selection.h"
#include "selection/shape_selection.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"

namespace {

using namespace pcan;

// One simulated scan of the thesis's map size, with normals, and a seed pixel on the floor below
// the scanner (row 0 looks 60 degrees down; the floor fills the bottom rows).
struct Panorama {
  core::Dataset dataset;
  std::uint32_t seedRow = 50, seedCol = 1289;
};

const Panorama& panorama() {
  static const Panorama p = [] {
    Panorama made;
    simulation::ScanSettings s;
    s.rows = 1068;
    s.cols = 2578;
    auto sim = simulation::simulateScans(simulation::makeFurnishedRoom(1), simulation::furnishedRoomScanners(1, 1), s);
    made.dataset = std::move(sim.value().dataset);
    (void)spatial::estimateNormals(made.dataset, spatial::NormalOptions{});
    return made;
  }();
  return p;
}

// Once per map and mode (the GUI builds it in the background when a map loads): the hierarchy of
// every seed's regions.
void buildHierarchy(benchmark::State& state, selection::Similarity similarity) {
  const Panorama& p = panorama();
  for (auto _ : state) {
    auto h = selection::RegionHierarchy::build(p.dataset, 0, similarity);
    if (!h) state.SkipWithError(h.error().describe().c_str());
    benchmark::DoNotOptimize(h.value().pixelCount());
  }
  state.counters["pixels"] = static_cast<double>(p.dataset.maps[0].pixelCount());
}
void BM_RegionHierarchyColour(benchmark::State& state) { buildHierarchy(state, selection::Similarity::Colour); }
void BM_RegionHierarchyNormal(benchmark::State& state) { buildHierarchy(state, selection::Similarity::Normal); }
BENCHMARK(BM_RegionHierarchyColour)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RegionHierarchyNormal)->Unit(benchmark::kMillisecond)->UseRealTime();

std::shared_ptr<const selection::RegionHierarchy> hierarchy(selection::Similarity similarity) {
  static const auto colour = std::make_shared<const selection::RegionHierarchy>(
      selection::RegionHierarchy::build(panorama().dataset, 0, selection::Similarity::Colour).value());
  static const auto normal = std::make_shared<const selection::RegionHierarchy>(
      selection::RegionHierarchy::build(panorama().dataset, 0, selection::Similarity::Normal).value());
  return similarity == selection::Similarity::Colour ? colour : normal;
}

// The first pass of a click: a growth from a seed on the floor (the largest region of the room)
// over the kept hierarchy, and its whole region's size (so every threshold is ready).
void growOnce(benchmark::State& state, selection::Similarity similarity) {
  const Panorama& p = panorama();
  const auto h = hierarchy(similarity);
  std::size_t reached = 0;
  for (auto _ : state) {
    auto g = selection::RegionGrowth::grow(h, p.seedRow, p.seedCol);
    if (!g) state.SkipWithError(g.error().describe().c_str());
    reached = g.value().pixels(1e9).size();
    benchmark::DoNotOptimize(reached);
  }
  state.counters["pixels"] = static_cast<double>(p.dataset.maps[0].pixelCount());
  state.counters["reached"] = static_cast<double>(reached);
}

void BM_RegionGrowColour(benchmark::State& state) {
  growOnce(state, selection::Similarity::Colour);
}
void BM_RegionGrowNormal(benchmark::State& state) {
  growOnce(state, selection::Similarity::Normal);
}
BENCHMARK(BM_RegionGrowColour)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RegionGrowNormal)->Unit(benchmark::kMillisecond)->UseRealTime();

// A drag: what the GUI does on a threshold change after the first pass: the region's run (a
// binary search), and the pixels between the old and the new run marked in (or cleared from) its
// mask. The thresholds sweep the colour range back and forth.
void BM_RegionDragStep(benchmark::State& state) {
  const Panorama& p = panorama();
  auto g = selection::RegionGrowth::grow(hierarchy(selection::Similarity::Colour), p.seedRow, p.seedCol);
  std::vector<std::uint8_t> mask(p.dataset.maps[0].pixelCount(), 0);
  double threshold = 0, step = 1.5;
  std::span<const std::uint32_t> shown = g.value().pixels(0);
  mask[shown.front()] = 1;
  for (auto _ : state) {
    if (threshold + step > 60 || threshold + step < 0) step = -step;
    threshold += step;
    const std::span<const std::uint32_t> region = g.value().pixels(threshold);
    // The runs nest: the bigger one's pixels before and after the smaller one change.
    const bool grew = region.size() > shown.size();
    const std::span<const std::uint32_t> big = grew ? region : shown, small = grew ? shown : region;
    const auto before = static_cast<std::size_t>(small.data() - big.data());
    for (std::size_t i = 0; i < before; ++i) mask[big[i]] = grew ? 1 : 0;
    for (std::size_t i = before + small.size(); i < big.size(); ++i) mask[big[i]] = grew ? 1 : 0;
    shown = region;
    benchmark::DoNotOptimize(mask.data());
  }
  state.counters["last region"] = static_cast<double>(shown.size());
}
BENCHMARK(BM_RegionDragStep)->Unit(benchmark::kMillisecond)->UseRealTime();

// The selection as sorted point ids and invalid pixels (what `pcannotate select region` prints and
// what adding it to a group takes), at a threshold holding most of the map.
void BM_RegionSelectionAt(benchmark::State& state) {
  const Panorama& p = panorama();
  auto g = selection::RegionGrowth::grow(hierarchy(selection::Similarity::Colour), p.seedRow, p.seedCol);
  std::size_t selected = 0;
  for (auto _ : state) {
    const selection::PixelSelection s = g.value().at(30.0);
    selected = s.points.size() + s.invalidPixels.size();
    benchmark::DoNotOptimize(selected);
  }
  state.counters["selected"] = static_cast<double>(selected);
}
BENCHMARK(BM_RegionSelectionAt)->Unit(benchmark::kMillisecond)->UseRealTime();

// One click on the floor of the same panorama's 2.6 M points (the largest smooth surface of the
// room): smooth-surface growth over the panorama's k-d tree or its neighbour graph, each built
// once beforehand, as the GUI keeps them.
const spatial::KdTree& panoramaTree() {
  static const spatial::KdTree tree(panorama().dataset.cloud);
  return tree;
}
const spatial::NeighbourGraph& panoramaGraph() {
  static const spatial::NeighbourGraph graph(panoramaTree(), 16);
  return graph;
}

template <typename Index>
void clickFloor(benchmark::State& state, const Index& index) {
  const Panorama& p = panorama();
  const std::int32_t seed = p.dataset.maps[0].pointIndex[p.seedRow * p.dataset.maps[0].cols + p.seedCol];
  std::size_t selected = 0;
  for (auto _ : state) {
    selected = selection::selectSmoothRegion(p.dataset.cloud, index, static_cast<std::uint32_t>(seed)).value().size();
    benchmark::DoNotOptimize(selected);
  }
  state.counters["selected"] = static_cast<double>(selected);
}

void BM_OneClickFloor(benchmark::State& state) {
  clickFloor(state, panoramaTree());
}
BENCHMARK(BM_OneClickFloor)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same click with the k nearest from the octree (no copy of the positions).
void BM_OneClickFloorOctree(benchmark::State& state) {
  static const spatial::Octree octree(panorama().dataset.cloud);
  const Panorama& p = panorama();
  const std::int32_t seed = p.dataset.maps[0].pointIndex[p.seedRow * p.dataset.maps[0].cols + p.seedCol];
  selection::SmoothGrowth growth;
  growth.octree = &octree;
  std::size_t selected = 0;
  for (auto _ : state) {
    selected = selection::selectSmoothRegion(p.dataset.cloud, {}, octree, static_cast<std::uint32_t>(seed), growth)
                   .value()
                   .size();
    benchmark::DoNotOptimize(selected);
  }
  state.counters["selected"] = static_cast<double>(selected);
}
BENCHMARK(BM_OneClickFloorOctree)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same click over the kept neighbour graph (its build is the next benchmark).
void BM_OneClickFloorGraph(benchmark::State& state) {
  clickFloor(state, panoramaGraph());
}
BENCHMARK(BM_OneClickFloorGraph)->Unit(benchmark::kMillisecond)->UseRealTime();

// Cluster mode: a click on the seat of chair 1 (beside the table, table + (-0.4, -0.8) at 0.47 m):
// the planes around it found, then the chair grown by radius queries.
void BM_OneClickChairCluster(benchmark::State& state) {
  const core::PointCloud& cloud = panorama().dataset.cloud;
  const spatial::KdTree& tree = panoramaTree();
  const auto seed = tree.knn(Eigen::Vector3f(2.6f, 1.2f, 0.47f) - cloud.origin.cast<float>(), 1).front().id;
  std::size_t selected = 0, planes = 0;
  for (auto _ : state) {
    auto r = selection::selectCluster(cloud, tree, seed);
    if (!r) state.SkipWithError(r.error().describe().c_str());
    selected = r.value().ids.size();
    planes = r.value().removedPlanes.size();
  }
  state.counters["selected"] = static_cast<double>(selected);
  state.counters["planes"] = static_cast<double>(planes);
}
BENCHMARK(BM_OneClickChairCluster)->Unit(benchmark::kMillisecond)->UseRealTime();

// The curvature the one-click needs, for a cloud whose file gave normals without it (the panorama's
// 2.6 M points as a PLY of positions): before issue 16 over the k-d tree, batched, into a cloud of
// positions of its own; now over the octree, each leaf's surroundings gathered (no copy of the
// cloud). Both indexes built beforehand, as the window keeps them.
void BM_CurvatureOverKdTree(benchmark::State& state) {
  const core::PointCloud& cloud = panorama().dataset.cloud;
  const spatial::KdTree& tree = panoramaTree();
  for (auto _ : state) {
    core::Dataset scratch;
    scratch.cloud.positions = cloud.positions;
    spatial::NormalOptions o;
    o.propagateOrientation = false;
    if (!spatial::estimateNormals(scratch, tree, o)) state.SkipWithError("failed");
    benchmark::DoNotOptimize(scratch.cloud.curvature.data());
  }
}
BENCHMARK(BM_CurvatureOverKdTree)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_CurvatureOverOctree(benchmark::State& state) {
  const core::PointCloud& cloud = panorama().dataset.cloud;
  static const spatial::Octree octree(cloud);
  for (auto _ : state) {
    auto c = spatial::estimateCurvature(cloud, octree);
    if (!c) state.SkipWithError("failed");
    benchmark::DoNotOptimize(c.value().data());
  }
}
BENCHMARK(BM_CurvatureOverOctree)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_NeighbourGraphBuild(benchmark::State& state) {
  for (auto _ : state) {
    const spatial::NeighbourGraph graph(panoramaTree(), 16);
    benchmark::DoNotOptimize(graph.pointCount());
  }
  state.counters["points"] = static_cast<double>(panorama().dataset.cloud.pointCount());
}
BENCHMARK(BM_NeighbourGraphBuild)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// Sphere and box selections on the 5 M point scene of octree_scene.h (origin at 0, so global =
// local), each grown to hold about 200 000 points: the octree query and the sort of the ids that
// selection's combine modes need. The octree is built once, as the GUI keeps it.
struct ShapeScene {
  core::PointCloud cloud;
  spatial::Octree tree;
  explicit ShapeScene(core::PointCloud c) : cloud(std::move(c)), tree(cloud) {}
};
// The scene's points come in generation order (consecutive points far apart, the worst case);
// the second scene holds the same points in Morton order, as a scan's own order nearly is.
const ShapeScene& shapeScene(bool mortonOrdered = false) {
  static const ShapeScene generated(bench::makeOctreeScene(5'000'000));
  static const ShapeScene ordered([] {
    core::PointCloud c = bench::makeOctreeScene(5'000'000);
    const auto order = spatial::mortonOrder(c);
    core::PointCloud sorted;
    sorted.positions.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) sorted.positions[i] = c.positions[order[i]];
    return sorted;
  }());
  return mortonOrdered ? ordered : generated;
}

void BM_SelectSphere200k(benchmark::State& state) {
  const ShapeScene& s = shapeScene();
  const double radius = 12.0 * bench::bisectScale(200'000, [&](double scale) {
                          return selection::selectSphere(s.tree, s.cloud, {10, 6, 0}, 12.0 * scale).size();
                        });
  std::size_t found = 0;
  for (auto _ : state) {
    found = selection::selectSphere(s.tree, s.cloud, {10, 6, 0}, radius).size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_SelectSphere200k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SelectBox200k(benchmark::State& state) {
  const ShapeScene& s = shapeScene();
  const double scale = bench::bisectScale(200'000, [&](double sc) {
    const auto b = bench::sceneBoxOfScale(sc);
    return selection::selectBox(s.tree, s.cloud, b.min.cast<double>(), b.max.cast<double>()).size();
  });
  const auto box = bench::sceneBoxOfScale(scale);
  std::size_t found = 0;
  for (auto _ : state) {
    found = selection::selectBox(s.tree, s.cloud, box.min.cast<double>(), box.max.cast<double>()).size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_SelectBox200k)->Unit(benchmark::kMillisecond)->UseRealTime();

// Screen tools on the same 5 M scene, seen from a corner of the room at 1280 x 720 (a camera as
// the GUI's): a lasso of the whole screen (a 16-gon inside the viewport's border) and a rectangle
// grown around the centre to about 200 000 points, both visible points only, then through.
selection::Camera sceneCamera() {
  return selection::Camera::lookingAt({1, 1, 1.6}, {10, 6, 0.5}, 70, 1280, 720);
}

// A 16-gon a little larger than the viewport, which clips it.
std::vector<Eigen::Vector2d> wholeScreenPolygon() {
  std::vector<Eigen::Vector2d> polygon;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * 3.14159265358979 * i / 16;
    polygon.emplace_back(640 + 700 * std::cos(a), 360 + 400 * std::sin(a));
  }
  return polygon;
}

// A rectangle of the viewport's shape around its centre, `half` pixels wide on each side.
struct Rectangle {
  double x0, y0, x1, y1;
};
Rectangle centredRectangle(double half) {
  return {640 - half, 360 - half * 0.5625, 640 + half, 360 + half * 0.5625};
}

// Args of the screen benchmarks: visible only (1) or through (0); Morton-ordered cloud (1) or as
// generated (0).
void screenCases(benchmark::internal::Benchmark* b) {
  b->Args({1, 0})->Args({0, 0})->Args({1, 1})->Args({0, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
}

void BM_LassoWholeScreen(benchmark::State& state) {
  const ShapeScene& s = shapeScene(state.range(1) != 0);
  const selection::Camera camera = sceneCamera();
  const std::vector<Eigen::Vector2d> polygon = wholeScreenPolygon();
  selection::ScreenOptions o;
  o.visibleOnly = state.range(0) != 0;
  std::size_t found = 0;
  for (auto _ : state) {
    found = selection::selectLasso(camera, s.cloud, s.tree, polygon, o).value().ids.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_LassoWholeScreen)->Apply(screenCases);

void BM_Rectangle200k(benchmark::State& state) {
  const ShapeScene& s = shapeScene(state.range(1) != 0);
  const selection::Camera camera = sceneCamera();
  selection::ScreenOptions o;
  o.visibleOnly = state.range(0) != 0;
  const auto select = [&](double half) {
    const Rectangle r = centredRectangle(half);
    return selection::selectRectangle(camera, s.cloud, s.tree, r.x0, r.y0, r.x1, r.y1, o).value().ids.size();
  };
  const double half = 640 * bench::bisectScale(200'000, [&](double scale) { return select(640 * scale); });
  std::size_t found = 0;
  for (auto _ : state) {
    found = select(half);
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_Rectangle200k)->Apply(screenCases);

// The GUI's way: the index of the whole view is built once when the camera comes to rest, then
// each mouse move of the lasso or rectangle asks it.
void BM_ScreenIndexBuild(benchmark::State& state) {
  const ShapeScene& s = shapeScene(state.range(1) != 0);
  selection::ViewOptions o;
  o.visibleOnly = state.range(0) != 0;
  selection::ScreenIndex index;
  for (auto _ : state) {
    if (!index.build(sceneCamera(), s.cloud, s.tree, o).ok()) state.SkipWithError("camera");
  }
  state.counters["binned"] = static_cast<double>(index.binnedCount());
}
BENCHMARK(BM_ScreenIndexBuild)->Apply(screenCases);

// As the window's index cache does it: a new index for every camera, so no buffer of the last
// build is reused.
void BM_ScreenIndexBuildNew(benchmark::State& state) {
  const ShapeScene& s = shapeScene(state.range(1) != 0);
  selection::ViewOptions o;
  o.visibleOnly = state.range(0) != 0;
  std::size_t binned = 0;
  for (auto _ : state) {
    selection::ScreenIndex index;
    if (!index.build(sceneCamera(), s.cloud, s.tree, o).ok()) state.SkipWithError("camera");
    binned = index.binnedCount();
  }
  state.counters["binned"] = static_cast<double>(binned);
}
BENCHMARK(BM_ScreenIndexBuildNew)->Apply(screenCases);

const selection::ScreenIndex& wholeViewIndex(bool visibleOnly, bool mortonOrdered) {
  static selection::ScreenIndex indexes[2][2];
  static bool built[2][2] = {};
  selection::ScreenIndex& index = indexes[visibleOnly][mortonOrdered];
  if (!built[visibleOnly][mortonOrdered]) {
    selection::ViewOptions o;
    o.visibleOnly = visibleOnly;
    (void)index.build(sceneCamera(), shapeScene(mortonOrdered).cloud, shapeScene(mortonOrdered).tree, o);
    built[visibleOnly][mortonOrdered] = true;
  }
  return index;
}

void BM_IndexedLassoWholeScreen(benchmark::State& state) {
  const selection::ScreenIndex& index = wholeViewIndex(state.range(0) != 0, state.range(1) != 0);
  const std::vector<Eigen::Vector2d> polygon = wholeScreenPolygon();
  std::size_t found = 0;
  for (auto _ : state) {
    found = index.lasso(polygon).ids.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_IndexedLassoWholeScreen)->Apply(screenCases);

void BM_IndexedRectangle200k(benchmark::State& state) {
  const selection::ScreenIndex& index = wholeViewIndex(state.range(0) != 0, state.range(1) != 0);
  const auto select = [&](double half) {
    const Rectangle r = centredRectangle(half);
    return index.rectangle(r.x0, r.y0, r.x1, r.y1).ids.size();
  };
  const double half = 640 * bench::bisectScale(200'000, [&](double scale) { return select(640 * scale); });
  std::size_t found = 0;
  for (auto _ : state) {
    found = select(half);
    benchmark::DoNotOptimize(found);
  }
  state.counters["selected"] = static_cast<double>(found);
}
BENCHMARK(BM_IndexedRectangle200k)->Apply(screenCases);

}  // namespace

BENCHMARK_MAIN();
