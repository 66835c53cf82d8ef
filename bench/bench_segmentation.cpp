// bench_segmentation: issue 6's sizes. Global planes on the simulated room (3 scans, about 1 M
// points, normals estimated beforehand); local fitting of all six types on a 50 000-point
// selection: a cylinder of radius 0.3 m with 2 mm noise, 30 % of it clutter from a floor beside it.
// The peers' side of the planes is bench/peers/bench_planes_peers.cpp. Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "segmentation/plane_detection.h"
#include "segmentation/shape_fitting.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"

namespace {

using namespace pcan;

const core::Dataset& room() {
  static const core::Dataset d = [] {
    simulation::ScanSettings s;
    s.rows = 420;
    s.cols = 840;
    auto sim = simulation::simulateScans(simulation::makeFurnishedRoom(1), simulation::furnishedRoomScanners(3, 1), s);
    core::Dataset made = std::move(sim.value().dataset);
    (void)spatial::estimateNormals(made, spatial::NormalOptions{});
    return made;
  }();
  return d;
}

void BM_GlobalPlanes1M(benchmark::State& state) {
  const core::Dataset& d = room();
  std::size_t planes = 0;
  for (auto _ : state) {
    auto r = segmentation::detectPlanes(d.cloud, {});
    planes = r.value().planes.size();
  }
  state.counters["points"] = static_cast<double>(d.cloud.pointCount());
  state.counters["planes"] = static_cast<double>(planes);
}
BENCHMARK(BM_GlobalPlanes1M)->Unit(benchmark::kMillisecond)->UseRealTime();

// How long a cancel takes to end the detection: the sink asks for it once the reported progress
// reaches the argument (per cent; 80 is where RANSAC ends and the refinement begins), and the
// iteration's time is from that request to detectPlanes' return (target 200 ms, issue 6).
void BM_PlaneDetectionCancelLatency(benchmark::State& state) {
  const core::Dataset& d = room();
  const double at = static_cast<double>(state.range(0)) / 100.0;
  struct CancelAt : core::ProgressSink {
    double at = 0;
    bool asked = false;
    std::chrono::steady_clock::time_point askedAt{};
    void report(double fraction, std::string_view) override {
      if (!asked && fraction >= at) {
        asked = true;
        askedAt = std::chrono::steady_clock::now();
      }
    }
    [[nodiscard]] bool isCancelRequested() const override { return asked; }
  };
  for (auto _ : state) {
    CancelAt sink;
    sink.at = at;
    auto r = segmentation::detectPlanes(d.cloud, {}, {}, &sink);
    const auto end = std::chrono::steady_clock::now();
    if (r.ok() || r.error().code != core::ErrorCode::Cancelled) {
      state.SkipWithError("the detection was not cancelled");
      return;
    }
    state.SetIterationTime(std::chrono::duration<double>(end - sink.askedAt).count());
  }
}
BENCHMARK(BM_PlaneDetectionCancelLatency)
    ->Arg(5)
    ->Arg(40)
    ->Arg(80)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(5)
    ->ComputeStatistics("max", [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); })
    ->ReportAggregatesOnly(true);

// 35 000 points on the cylinder's side (exact normals, 2 mm noise along them) and 15 000 on the
// floor it stands on.
core::PointCloud cylinderSelection() {
  core::PointCloud c;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.002);
  for (int i = 0; i < 35000; ++i) {
    const double a = 2 * std::numbers::pi * u(rng), z = 1.5 * u(rng), r = 0.3 + noise(rng);
    c.positions.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), static_cast<float>(z)});
    c.normals.push_back({static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f});
  }
  for (int i = 0; i < 15000; ++i) {
    c.positions.push_back({static_cast<float>(0.4 + 0.6 * u(rng)), static_cast<float>(0.6 * u(rng) - 0.3),
                           static_cast<float>(noise(rng))});
    c.normals.push_back({0, 0, 1});
  }
  return c;
}

void BM_FitSixTypes50k(benchmark::State& state) {
  static const core::PointCloud c = cylinderSelection();
  std::vector<std::uint32_t> all(c.pointCount());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  bool cylinder = false;
  for (auto _ : state) {
    auto r = segmentation::fitShapes(c, all);
    cylinder = r.value().recommended == core::PrimitiveType::Cylinder;
  }
  state.counters["recommended cylinder"] = cylinder ? 1 : 0;
}
BENCHMARK(BM_FitSixTypes50k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
