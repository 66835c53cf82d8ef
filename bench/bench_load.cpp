// bench_load: how fast each reader loads the files of bench_make_clouds (docs/performance.md): PLY
// and PTX by readPly / readPtx, LAS, PCD, XYZ, PTS and E57 through readDataset, as File > Open does.
//
//   bench_make_clouds /tmp/pcan-bench
//   PCAN_BENCH_DATA=/tmp/pcan-bench bench_load [--benchmark_filter=...] [--benchmark_repetitions=5]
//
// Benchmarks, for each file (missing ones are reported as errors, not run):
//   bytes/FILE         read() of the whole file into a buffer allocated once: the floor, like cat
//   load/FILE          the file's reader into a new Dataset each iteration. Whether its pages are
//                      fresh is up to glibc: arrays over 32 MiB (10 M points) are always mmapped
//                      anew; smaller ones come back already touched once earlier frees have raised
//                      glibc's mmap and trim thresholds (the `faults` counter tells which happened)
//   reload/FILE        readPlyInto the same Dataset every iteration (PLY only): no fresh pages at all
//   load_fresh/FILE    the same as load/ with every large array in fresh pages (M_MMAP_THRESHOLD
//                      forced low), what the first load in a process costs; registered last because
//                      mallopt() changes the rest of the process
// Counters: points/s and bytes/s (rates), faults = minor page faults per iteration.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "io/dataset_io.h"
#include "io/ply/ply_reader.h"
#include "io/ptx/ptx_reader.h"

namespace {

std::string dataDir() {
  const char* env = std::getenv("PCAN_BENCH_DATA");
  return env && *env ? env : "/tmp/pcan-bench";
}

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Reads the whole file once so it is in the page cache; false when it cannot be read.
bool warmPageCache(const std::string& path, std::vector<char>& buffer) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const auto size = std::filesystem::file_size(path);
  buffer.resize(size);
  std::size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd, buffer.data() + got, size - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return got == size;
}

enum class Kind { Bytes, Load, Reload, LoadFresh };

void BM_File(benchmark::State& state, const std::string& name, Kind kind) {
  const std::string path = dataDir() + "/" + name;
  std::vector<char> buffer;
  if (!std::filesystem::exists(path) || !warmPageCache(path, buffer)) {
    state.SkipWithError((path + " is missing: run bench_make_clouds " + dataDir()).c_str());
    return;
  }
  const bool ptx = name.ends_with(".ptx");
  const bool ply = name.ends_with(".ply");
  if (kind == Kind::LoadFresh) {
    // Fixed thresholds also switch off glibc's dynamic mmap threshold: every array above 128 KiB
    // is mmapped and unmapped on free, so each iteration first-touches fresh pages.
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024);
  }
  if (kind == Kind::Reload && !ply) {
    state.SkipWithError("only PLY has a reload variant (readPlyInto)");
    return;
  }
  if (kind != Kind::Bytes) buffer = {};
  pcan::core::Dataset reused;  // Kind::Reload: loaded once untimed, so every timed load reuses its memory
  if (kind == Kind::Reload && !pcan::io::readPlyInto(path, reused)) {
    state.SkipWithError(("cannot load " + path).c_str());
    return;
  }
  std::size_t points = 0;
  long faults = 0;
  for (auto _ : state) {
    const long before = minorFaults();
    if (kind == Kind::Bytes) {
      const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      std::size_t got = 0;
      for (ssize_t n; (n = ::read(fd, buffer.data() + got, buffer.size() - got)) > 0;) got += static_cast<std::size_t>(n);
      ::close(fd);
      benchmark::DoNotOptimize(buffer.data());
      if (got != buffer.size()) {
        state.SkipWithError("short read");
        break;
      }
      points = 0;
    } else if (kind == Kind::Reload) {
      if (auto st = pcan::io::readPlyInto(path, reused); !st) {
        state.SkipWithError(st.error().describe().c_str());
        break;
      }
      points = reused.cloud.pointCount();
      benchmark::DoNotOptimize(reused.cloud.positions.data());
    } else {
      auto loaded = ptx ? pcan::io::readPtx({path}) : ply ? pcan::io::readPly(path) : pcan::io::readDataset({path});
      if (!loaded) {
        state.SkipWithError(loaded.error().describe().c_str());
        break;
      }
      points = loaded.value().cloud.pointCount();
      benchmark::DoNotOptimize(loaded.value().cloud.positions.data());
      faults += minorFaults() - before;
      // Freeing the dataset is not part of the load (bench_peers does the same for every loader).
      state.PauseTiming();
      { auto discard = std::move(loaded); }
      state.ResumeTiming();
      continue;
    }
    faults += minorFaults() - before;
  }
  const auto iterations = static_cast<double>(state.iterations());
  const auto bytes = static_cast<double>(std::filesystem::file_size(path));
  if (points > 0) state.counters["points/s"] = benchmark::Counter(static_cast<double>(points) * iterations, benchmark::Counter::kIsRate);
  state.counters["bytes/s"] = benchmark::Counter(bytes * iterations, benchmark::Counter::kIsRate, benchmark::Counter::kIs1024);
  state.counters["faults"] = benchmark::Counter(static_cast<double>(faults) / std::max(1.0, iterations));
}

const std::vector<std::string> kFiles{
    "room-1m-binary.ply", "room-10m-binary.ply", "room-1m-ascii.ply", "room-10m-ascii.ply", "room-1m.ptx",
    "room-10m.las",       "room-10m.pcd",        "room-10m.xyz",      "room-10m.pts",       "room-10m.e57",
};

}  // namespace

int main(int argc, char** argv) {
  for (const auto& [prefix, kind] : {std::pair{"bytes/", Kind::Bytes}, std::pair{"load/", Kind::Load},
                                     std::pair{"reload/", Kind::Reload}, std::pair{"load_fresh/", Kind::LoadFresh}}) {
    for (const auto& file : kFiles) {
      if (kind == Kind::Reload && !file.ends_with(".ply")) continue;
      benchmark::RegisterBenchmark((prefix + file).c_str(), BM_File, file, kind)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
