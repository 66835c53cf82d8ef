// bench_simulate: `pcannotate simulate` with its defaults (3 scans of 1000 x 2000 pixels, about
// 5.8 M points), in memory and with the PTX set and truth written (issue 3: under 5 s).
// PCAN_BENCH_DATA names the output folder (default /tmp/pcan-bench); results in docs/performance.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/ptx/ptx_writer.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "simulation/truth_files.h"

namespace {

using namespace pcan::simulation;

std::string outputDir() {
  const char* dir = std::getenv("PCAN_BENCH_DATA");
  const std::string path = std::string(dir ? dir : "/tmp/pcan-bench") + "/simulated-room";
  std::filesystem::create_directories(path);
  return path;
}

void BM_SimulateInMemory(benchmark::State& state) {
  std::size_t points = 0;
  for (auto _ : state) {
    auto r = simulateScans(makeFurnishedRoom(1), furnishedRoomScanners(3, 1), ScanSettings{});
    if (!r) state.SkipWithError(r.error().describe().c_str());
    points = r.value().dataset.cloud.pointCount();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulateInMemory)->Unit(benchmark::kMillisecond)->Iterations(3);

// What the command does: simulate, write three PTX files and the truth.
void BM_SimulateAndWrite(benchmark::State& state) {
  const std::string dir = outputDir();
  for (auto _ : state) {
    const Scene scene = makeFurnishedRoom(1);
    const auto poses = furnishedRoomScanners(3, 1);
    const ScanSettings settings;
    auto r = simulateScans(scene, poses, settings);
    if (!r) state.SkipWithError(r.error().describe().c_str());
    std::vector<TruthScan> files(3);
    for (std::size_t k = 0; k < 3; ++k) {
      files[k].ptxFile = "scan_" + std::to_string(k) + ".ptx";
      files[k].truthFile = "scan_" + std::to_string(k) + ".truth";
      pcan::io::PtxWriteOptions o;
      o.maps = {k};
      if (!pcan::io::writePtx(dir + "/" + files[k].ptxFile, r.value().dataset, o)) state.SkipWithError("PTX write");
      if (!writePixelTruth(dir + "/" + files[k].truthFile, r.value().pixelInstances[k])) state.SkipWithError("truth");
    }
    if (!writeTruthJson(dir + "/truth.json", describeTruth(scene, poses, settings, files))) state.SkipWithError("json");
  }
}
BENCHMARK(BM_SimulateAndWrite)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
