// bench_annotation: the annotation model at issue 5's sizes, on a 5 M-point dataset: adding 1 M
// points to a group that holds 1 M, moving 1 M points from one group to another (each with its
// undo step), undoing such a step; the ids in one run, or spread every 5th point over the cloud.
// Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include <numeric>

#include "annotation/annotation.h"

namespace {

using namespace pcan;

constexpr std::uint32_t kPoints = 5'000'000, kMillion = 1'000'000;

// A million ids: [from, from + 1 M) when contiguous, else from, from + 5, ... (wrapping).
std::vector<std::uint32_t> million(std::uint32_t from, bool spread) {
  std::vector<std::uint32_t> ids(kMillion);
  for (std::uint32_t i = 0; i < kMillion; ++i) ids[i] = spread ? (from + 5 * i) % kPoints : from + i;
  std::sort(ids.begin(), ids.end());  // as selections come
  return ids;
}

struct Scene {
  annotation::Annotation a{kPoints, {}};
  std::uint32_t first = 0, second = 0;
  explicit Scene(bool spread) {
    first = a.createGroup().value();
    second = a.createGroup().value();
    (void)a.add(first, million(0, spread));
  }
};

void BM_AddMillionToGroupHoldingMillion(benchmark::State& state) {
  const bool spread = state.range(0) != 0;
  Scene s(spread);
  const std::vector<std::uint32_t> more = million(spread ? 1 : kMillion, spread);
  for (auto _ : state) {
    const auto r = s.a.add(s.first, more);
    benchmark::DoNotOptimize(r.value().added);
    state.PauseTiming();
    (void)s.a.undo();
    state.ResumeTiming();
  }
  state.counters["group"] = static_cast<double>(s.a.group(s.first)->pointCount);
}
BENCHMARK(BM_AddMillionToGroupHoldingMillion)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MoveMillionBetweenGroups(benchmark::State& state) {
  const bool spread = state.range(0) != 0;
  Scene s(spread);
  const std::vector<std::uint32_t> ids = million(0, spread);
  for (auto _ : state) {
    const auto r = s.a.add(s.second, ids);
    benchmark::DoNotOptimize(r.value().added);
    state.PauseTiming();
    (void)s.a.undo();
    state.ResumeTiming();
  }
}
BENCHMARK(BM_MoveMillionBetweenGroups)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_UndoMillionMove(benchmark::State& state) {
  const bool spread = state.range(0) != 0;
  Scene s(spread);
  const std::vector<std::uint32_t> ids = million(0, spread);
  for (auto _ : state) {
    state.PauseTiming();
    (void)s.a.add(s.second, ids);
    state.ResumeTiming();
    (void)s.a.undo();
  }
}
BENCHMARK(BM_UndoMillionMove)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
