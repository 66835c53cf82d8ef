// bench_peers: load time of the same file by PointCloudAnnotator, PCL and Open3D, in one program
// with one clock (docs/performance.md). Built only with -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_peers [--runs N] [--only LOADER] [--threads T] [--tsv] FILE...
//
// Loaders:
//   pcan     pcan::io::readPly / readPtx, the other formats through readDataset (both cores)
//   pcan-reload  pcan::io::readPlyInto one Dataset kept across the runs (reuses its memory; PLY only)
//   pcl      pcl::io::loadPLYFile / loadPCDFile into pcl::PointCloud<pcl::PointXYZRGBNormal>: the typed
//            cloud a PCL program works on (parse into PCLPointCloud2, then fromPCLPointCloud2)
//   pcl2     pcl::io::loadPLYFile / loadPCDFile into pcl::PCLPointCloud2: PCL's raw blob, its fastest path
//   open3d   open3d::io::ReadPointCloud into open3d::geometry::PointCloud (PLY, PCD: with normals and
//            colours; PTS: with colours; XYZ: positions only, the three first columns, as Open3D reads them)
// PCL reads PLY and PCD only, Open3D no PTX, LAS or E57; those cells are skipped. Each loader loads each file N times (default
// 5) after one read of the file into the page cache; the time runs from the call until the cloud is
// in memory (freeing it is not counted). "first" is the first load of the process (fresh heap
// pages, lazy initialisation), "best" the fastest of the N. --only runs one loader, so that a
// script can give each loader a process of its own; --threads T lets oneTBB (our loaders) use at
// most T threads; --tsv prints "file<TAB>loader<TAB>points<TAB>first_s<TAB>best_s<TAB>threads"
// lines instead of the table, threads being the process's CPU time over the wall time of the N
// loads (how many cores the loader kept busy).
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>
#include <open3d/utility/Logging.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/dataset_io.h"
#include "io/ply/ply_reader.h"
#include "io/ptx/ptx_reader.h"

namespace {

using Clock = std::chrono::steady_clock;

// One timed load: returns the number of points, or nothing when this loader cannot read the file.
// The loaded cloud is kept in `keep` so that its destruction happens after the clock stops.
struct Loader {
  std::string name;
  std::function<std::optional<std::size_t>(const std::string&, std::shared_ptr<void>& keep)> load;
};

bool isPtx(const std::string& path) { return path.ends_with(".ptx"); }
bool isPly(const std::string& path) { return path.ends_with(".ply"); }
bool isPcd(const std::string& path) { return path.ends_with(".pcd"); }

// PCL's loader of the file's format: 0 on success, as PCL returns.
template <typename Cloud>
int pclLoad(const std::string& path, Cloud& cloud) {
  return isPly(path) ? pcl::io::loadPLYFile(path, cloud) : pcl::io::loadPCDFile(path, cloud);
}

std::vector<Loader> loaders() {
  return {
      {"pcan",
       [](const std::string& path, std::shared_ptr<void>& keep) -> std::optional<std::size_t> {
         auto r = isPtx(path) ? pcan::io::readPtx({path}) : isPly(path) ? pcan::io::readPly(path) : pcan::io::readDataset({path});
         if (!r) {
           std::cerr << r.error().describe() << "\n";
           return std::nullopt;
         }
         auto d = std::make_shared<pcan::core::Dataset>(std::move(r.value()));
         const std::size_t n = d->cloud.pointCount();
         keep = d;
         return n;
       }},
      {"pcan-reload",  // readPlyInto one Dataset kept across runs: "best" is a reload into reused memory
       [](const std::string& path, std::shared_ptr<void>& keep) -> std::optional<std::size_t> {
         static pcan::core::Dataset reused;
         if (!isPly(path)) return std::nullopt;
         if (auto s = pcan::io::readPlyInto(path, reused); !s) {
           std::cerr << s.error().describe() << "\n";
           return std::nullopt;
         }
         keep.reset();
         return reused.cloud.pointCount();
       }},
      {"pcl",
       [](const std::string& path, std::shared_ptr<void>& keep) -> std::optional<std::size_t> {
         if (!isPly(path) && !isPcd(path)) return std::nullopt;
         auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZRGBNormal>>();
         if (pclLoad(path, *cloud) != 0) return std::nullopt;
         keep = cloud;
         return cloud->size();
       }},
      {"pcl2",
       [](const std::string& path, std::shared_ptr<void>& keep) -> std::optional<std::size_t> {
         if (!isPly(path) && !isPcd(path)) return std::nullopt;
         auto blob = std::make_shared<pcl::PCLPointCloud2>();
         if (pclLoad(path, *blob) != 0) return std::nullopt;
         keep = blob;
         return std::size_t{blob->width} * blob->height;
       }},
      {"open3d",
       [](const std::string& path, std::shared_ptr<void>& keep) -> std::optional<std::size_t> {
         const bool xyz = path.ends_with(".xyz"), pts = path.ends_with(".pts");
         if (!isPly(path) && !isPcd(path) && !xyz && !pts) return std::nullopt;
         auto cloud = std::make_shared<open3d::geometry::PointCloud>();
         if (!open3d::io::ReadPointCloud(path, *cloud) || cloud->points_.empty()) return std::nullopt;
         if (!xyz && !cloud->HasColors()) return std::nullopt;
         if (!xyz && !pts && !cloud->HasNormals()) return std::nullopt;
         keep = cloud;
         return cloud->points_.size();
       }},
  };
}

void warmPageCache(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> buf(1 << 20);
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
  }
}

struct Row {
  std::string file, loader;
  std::optional<std::size_t> points;
  double first = 0, best = 0, threads = 0;
};

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::string only;
  bool tsv = false;
  std::unique_ptr<tbb::global_control> threadLimit;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::stoi(argv[++i]));
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (arg == "--threads" && i + 1 < argc) {
      threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                          static_cast<std::size_t>(std::max(1, std::stoi(argv[++i]))));
    } else if (arg == "--tsv") {
      tsv = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::cerr << "usage: bench_peers [--runs N] [--only pcan|pcan-reload|pcl|pcl2|open3d] [--threads T] [--tsv] FILE...\n";
      return 2;
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    std::cerr << "usage: bench_peers [--runs N] [--only pcan|pcan-reload|pcl|pcl2|open3d] [--threads T] [--tsv] FILE...\n";
    return 2;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);  // "no curvature field" warnings per load
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);

  std::vector<Row> rows;
  for (const auto& loader : loaders()) {
    if (!only.empty() && loader.name != only) continue;
    for (const auto& file : files) {
      warmPageCache(file);
      Row row{file, loader.name, std::nullopt, 0, 0, 0};
      double wall = 0;
      const double cpu = cpuSeconds();
      for (int r = 0; r < runs; ++r) {
        std::shared_ptr<void> keep;
        const auto start = Clock::now();
        const auto n = loader.load(file, keep);
        const double s = std::chrono::duration<double>(Clock::now() - start).count();
        wall += s;
        keep.reset();
        if (!n) break;
        row.points = n;
        if (r == 0) row.first = row.best = s;
        row.best = std::min(row.best, s);
      }
      row.threads = wall > 0 ? (cpuSeconds() - cpu) / wall : 0;  // freeing is in the CPU time: a little high
      rows.push_back(row);
    }
  }

  if (tsv) {
    for (const auto& r : rows) {
      if (r.points)
        std::printf("%s\t%s\t%zu\t%.6f\t%.6f\t%.2f\n", r.file.c_str(), r.loader.c_str(), *r.points, r.first, r.best,
                    r.threads);
    }
    return 0;
  }
  std::printf("| file | loader | points | first (s) | best of %d (s) | Mpoints/s |\n|---|---|---:|---:|---:|---:|\n",
              runs);
  for (const auto& r : rows) {
    if (!r.points) {
      std::printf("| %s | %s | - | - | - | - |\n", r.file.c_str(), r.loader.c_str());
      continue;
    }
    std::printf("| %s | %s | %zu | %.4f | %.4f | %.1f |\n", r.file.c_str(), r.loader.c_str(), *r.points, r.first,
                r.best, static_cast<double>(*r.points) / r.best / 1e6);
  }
  return 0;
}
