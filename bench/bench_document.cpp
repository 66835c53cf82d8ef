// bench_document: what the document's kept indexes save (issue 13). A script of 100 `select
// region` lines on the sample room (samples/two-scan-room.ptx), each from another seed pixel:
// before, every line built its map's region hierarchy (the one-shot RegionGrowth::grow the command
// line called); now the document's IndexCache builds it once and every line reuses it.
// Results in docs/performance.md ("The document").
#include <benchmark/benchmark.h>

#include <memory>

#include "document/document.h"
#include "document/dataset_loading.h"
#include "selection/region_growing.h"

namespace {

using namespace pcan;

constexpr int kLines = 100;

document::Document& sampleRoom() {
  static const std::unique_ptr<document::Document> doc = [] {
    document::OpenOptions o;
    o.load.normals = document::NormalsOnLoad::Skip;  // colour growing needs none
    return std::move(document::Document::open({PCAN_SAMPLE_PTX}, o)).value();
  }();
  return *doc;
}

// The seed of line k: pixels spread over the first map.
std::pair<std::uint32_t, std::uint32_t> seedOf(const core::PanoramicMap& m, int k) {
  return {static_cast<std::uint32_t>((k * 7) % m.rows), static_cast<std::uint32_t>((k * 13) % m.cols)};
}

void BM_HundredRegionLinesRebuildingTheHierarchy(benchmark::State& state) {
  const core::Dataset& d = sampleRoom().dataset();
  std::size_t selected = 0;
  for (auto _ : state) {
    for (int k = 0; k < kLines; ++k) {
      const auto [row, col] = seedOf(d.maps[0], k);
      auto g = selection::RegionGrowth::grow(d, 0, row, col, selection::Similarity::Colour);
      selected += g.value().at(25).points.size();
    }
  }
  benchmark::DoNotOptimize(selected);
}
BENCHMARK(BM_HundredRegionLinesRebuildingTheHierarchy)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HundredRegionLinesThroughTheDocument(benchmark::State& state) {
  for (auto _ : state) {
    state.PauseTiming();
    document::IndexCache fresh(sampleRoom().sharedDataset());  // the first line builds, as in a new script
    state.ResumeTiming();
    for (int k = 0; k < kLines; ++k) {
      const auto [row, col] = seedOf(fresh.dataset().maps[0], k);
      auto h = fresh.regionHierarchy(0, selection::Similarity::Colour);
      auto g = selection::RegionGrowth::grow(h.value(), row, col);
      document::TemporarySelection picked;
      picked.points = g.value().at(25).points;
      sampleRoom().select(picked, selection::CombineMode::Replace);
    }
    if (fresh.builds(document::IndexKind::RegionHierarchy) != 1) state.SkipWithError("the hierarchy was rebuilt");
  }
}
BENCHMARK(BM_HundredRegionLinesThroughTheDocument)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
