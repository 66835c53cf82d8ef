// bench_selection: the selection tools at the sizes issue 4 names. Region growing on a simulated
// 2 578 x 1 068 panorama (the thesis's map size): the first pass from a seed on the floor (the
// largest region of the room) by colour and by normal, and a threshold change after it.
// Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include "octree_scene.h"
#include "selection/region_growing.h"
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

void growOnce(benchmark::State& state, selection::Similarity similarity) {
  const Panorama& p = panorama();
  std::size_t reached = 0;
  for (auto _ : state) {
    auto g = selection::RegionGrowth::grow(p.dataset, 0, p.seedRow, p.seedCol, similarity);
    if (!g) state.SkipWithError(g.error().describe().c_str());
    reached = g.value().pixelsInJoinOrder(1e9).size();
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

// A drag: what the GUI does on a threshold change after the pass: the region's prefix of the join
// order (a binary search), and the pixels between the old and the new prefix marked in (or
// cleared from) its mask. The thresholds sweep the colour range back and forth.
void BM_RegionDragStep(benchmark::State& state) {
  const Panorama& p = panorama();
  auto g = selection::RegionGrowth::grow(p.dataset, 0, p.seedRow, p.seedCol, selection::Similarity::Colour);
  std::vector<std::uint8_t> mask(p.dataset.maps[0].pixelCount(), 0);
  double threshold = 0, step = 1.5;
  std::size_t shown = 1;
  mask[g.value().pixelsInJoinOrder(0).front()] = 1;
  for (auto _ : state) {
    if (threshold + step > 60 || threshold + step < 0) step = -step;
    threshold += step;
    const auto region = g.value().pixelsInJoinOrder(threshold);
    const auto all = g.value().pixelsInJoinOrder(1e9);
    for (std::size_t i = std::min(shown, region.size()); i < std::max(shown, region.size()); ++i) {
      mask[all[i]] = region.size() > shown ? 1 : 0;
    }
    shown = region.size();
    benchmark::DoNotOptimize(mask.data());
  }
  state.counters["last region"] = static_cast<double>(shown);
}
BENCHMARK(BM_RegionDragStep)->Unit(benchmark::kMillisecond)->UseRealTime();

// The selection as sorted point ids and invalid pixels (what `pcannotate select region` prints and
// what adding it to a group takes), at a threshold holding most of the map.
void BM_RegionSelectionAt(benchmark::State& state) {
  const Panorama& p = panorama();
  auto g = selection::RegionGrowth::grow(p.dataset, 0, p.seedRow, p.seedCol, selection::Similarity::Colour);
  std::size_t selected = 0;
  for (auto _ : state) {
    const selection::PixelSelection s = g.value().at(30.0);
    selected = s.points.size() + s.invalidPixels.size();
    benchmark::DoNotOptimize(selected);
  }
  state.counters["selected"] = static_cast<double>(selected);
}
BENCHMARK(BM_RegionSelectionAt)->Unit(benchmark::kMillisecond)->UseRealTime();

// Sphere and box selections on the 5 M point scene of octree_scene.h (origin at 0, so global =
// local), each grown to hold about 200 000 points: the octree query and the sort of the ids that
// selection's combine modes need. The octree is built once, as the GUI keeps it.
struct ShapeScene {
  core::PointCloud cloud = bench::makeOctreeScene(5'000'000);
  spatial::Octree tree{cloud};
};
const ShapeScene& shapeScene() {
  static const ShapeScene s;
  return s;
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

}  // namespace

BENCHMARK_MAIN();
