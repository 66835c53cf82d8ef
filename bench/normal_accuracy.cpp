// bench_normal_accuracy: normals on a `pcannotate simulate` folder against its analytic truth
// (docs/performance.md, "Normal accuracy"), for our estimators and for normals other programs wrote.
//
//   bench_normal_accuracy DIR [--k K] [--min-radius M] [--only METHOD] [--surfaces]
//                         [--min-share PERCENT] [--normals NAME=FILE]...
//
// Loads DIR's PTX set, then for each of our methods estimates normals and prints, per primitive
// type, the mean / median / 90th percentile angle to the true normal and the fraction wrongly
// flipped (pointing away from the scanner that saw the point), with the wall-clock and the CPU
// time (all threads) of estimateNormals:
//   grid        scan-grid neighbourhoods, oriented toward the scanners (what a PTX load does)
//   knn-view    k-d tree neighbourhoods of the same points, oriented toward the scanners
//   knn-prop    k-d tree neighbourhoods, oriented by propagation: the points as an unordered PLY
//   knn-plain   k nearest only (--min-radius 0), oriented toward the scanners: what peers compute
// --only runs that one of our methods. --surfaces then prints, per planar surface with over 1 % of
// the points (--min-share PERCENT), the share of its points within 10 degrees and beyond 60
// degrees for every method and every --normals file (issue 12's per-surface test).
// Each --normals FILE holds raw little-endian float32 nx ny nz per point in the PTX set's point
// order (bench_normals_peers --write-normals writes them).
#include "simulation/normal_accuracy.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "io/ptx/ptx_reader.h"
#include "spatial/normal_estimation.h"

namespace {

using pcan::simulation::NormalAccuracy;

void printRow(const std::string& method, double seconds, const NormalAccuracy& a) {
  std::printf("| %s | %.2f |", method.c_str(), seconds);
  for (const auto& s : a.byPrimitive) std::printf(" %.2f / %.2f |", s.meanDeg, s.medianDeg);
  std::printf(" %.2f / %.2f / %.2f | %.3f %% |\n", a.all.meanDeg, a.all.medianDeg, a.all.p90Deg,
              100.0 * a.all.wronglyFlipped);
}

void printHeader(const NormalAccuracy& a) {
  std::printf("| method | seconds |");
  for (const auto& s : a.byPrimitive) std::printf(" %s (%zu pts) mean / median ° |", s.name.c_str(), s.points);
  std::printf(" all mean / median / p90 ° | wrongly flipped |\n|---|---:|");
  for (std::size_t i = 0; i < a.byPrimitive.size(); ++i) std::printf("---:|");
  std::printf("---:|---:|\n");
}

// "wall 3", or "table 1 #14 +z" for one face of a box (the instance id and the face's normal axis).
std::string surfaceLabel(const pcan::simulation::Truth& truth, std::uint32_t instance) {
  const pcan::simulation::TruthInstance* t = truth.find(instance);
  int faces = 0;
  for (const auto& other : truth.instances) faces += other.objectName == t->objectName ? 1 : 0;
  if (faces == 1) return t->objectName;
  const auto& n = t->primitive.parameters;
  int axis = 0;
  for (int a = 1; a < 3; ++a) axis = std::abs(n[a]) > std::abs(n[axis]) ? a : axis;
  const char sign = n[axis] >= 0 ? '+' : '-';
  const double height = 0.5 * (t->boundsMin.z() + t->boundsMax.z());
  char label[160];
  std::snprintf(label, sizeof label, "%s #%u %c%c, z %.2f m", t->objectName.c_str(), instance, sign, "xyz"[axis],
                height);
  return label;
}

using SurfaceTable = std::vector<std::pair<std::string, std::vector<pcan::simulation::SurfaceNormalStats>>>;

void printSurfaces(const pcan::simulation::Truth& truth, const SurfaceTable& table, std::size_t pointCount,
                   double minSharePercent) {
  if (table.empty()) return;
  std::printf("\nper planar surface with over %g %% of the points: within 10 ° / beyond 60 ° (%%)\n\n| surface | points |",
              minSharePercent);
  for (const auto& [name, stats] : table) std::printf(" %s |", name.c_str());
  std::printf("\n|---|---:|");
  for (std::size_t i = 0; i < table.size(); ++i) std::printf("---:|");
  std::printf("\n");
  const auto& first = table.front().second;
  for (std::size_t s = 0; s < first.size(); ++s) {
    const pcan::simulation::TruthInstance* t = truth.find(first[s].instance);
    if (t->primitive.type != pcan::core::PrimitiveType::Plane || 100.0 * static_cast<double>(first[s].points) <= minSharePercent * static_cast<double>(pointCount)) {
      continue;
    }
    std::printf("| %s | %zu |", surfaceLabel(truth, first[s].instance).c_str(), first[s].points);
    for (const auto& [name, stats] : table) {
      std::printf(" %.2f / %.3f |", 100 * stats[s].within10Deg, 100 * stats[s].beyond60Deg);
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_normal_accuracy DIR [--k K] [--min-radius M] [--normals NAME=FILE]...\n");
    return 2;
  }
  const std::string dir = argv[1];
  int k = 16;
  std::optional<double> minRadius;
  std::vector<std::pair<std::string, std::string>> external;
  bool surfaces = false;
  std::string only;
  double minSharePercent = 1.0;
  for (int i = 2; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--surfaces") {
      surfaces = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) break;
    const std::string value = argv[i + 1];
    if (flag == "--k") k = std::stoi(value);
    if (flag == "--only") only = value;
    if (flag == "--min-share") minSharePercent = std::stod(value);
    if (flag == "--min-radius") minRadius = std::stod(value);
    if (flag == "--normals") {
      const auto eq = value.find('=');
      external.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    }
  }
  auto truth = pcan::simulation::readTruthSet(dir);
  if (!truth) {
    std::fprintf(stderr, "%s\n", truth.error().describe().c_str());
    return 1;
  }
  std::vector<std::string> ptx;
  for (const auto& s : truth.value().truth.scans) {
    const std::string path = dir + "/" + s.ptxFile;
    if (ptx.empty() || ptx.back() != path) ptx.push_back(path);
  }
  auto loaded = pcan::io::readPtx(ptx);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().describe().c_str());
    return 1;
  }
  const pcan::core::Dataset scans = std::move(loaded.value());
  std::printf("%zu points in %zu scans, k = %d\n\n", scans.cloud.pointCount(), scans.maps.size(), k);

  auto evaluate = [&](const pcan::core::PointCloud& normalsOf) {
    return pcan::simulation::evaluateNormals(scans.cloud, normalsOf.normals, truth.value().truth,
                                             truth.value().pixelInstances);
  };
  auto bySurface = [&](const pcan::core::PointCloud& normalsOf) {
    return pcan::simulation::evaluateNormalsBySurface(scans.cloud, normalsOf.normals, truth.value().truth,
                                                      truth.value().pixelInstances);
  };
  SurfaceTable surfaceTable;
  bool header = false;
  struct Method {
    const char* name;
    bool grid, keepScanners;
    std::optional<double> minimumRadius;
  };
  const Method methods[] = {{"grid", true, true, minRadius},
                            {"knn-view", false, true, minRadius},
                            {"knn-prop", false, false, minRadius},
                            {"knn-plain", false, true, 0.0}};
  for (const Method& m : methods) {
    if (!only.empty() && only != m.name) continue;
    pcan::core::Dataset d;
    d.cloud.origin = scans.cloud.origin;
    d.cloud.positions = scans.cloud.positions;
    if (m.keepScanners) {
      d.cloud.scanIndex = scans.cloud.scanIndex;
      d.cloud.row = scans.cloud.row;
      d.cloud.col = scans.cloud.col;
      d.maps = scans.maps;
    }
    pcan::spatial::NormalOptions o;
    o.neighbourCount = k;
    o.useScanGrid = m.grid;
    o.minimumRadius = m.minimumRadius;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpuStart = std::clock();  // the process's CPU time, all threads
    auto r = pcan::spatial::estimateNormals(d, o);
    const double cpuSeconds = static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!r) {
      std::fprintf(stderr, "%s: %s\n", m.name, r.error().describe().c_str());
      return 1;
    }
    const NormalAccuracy a = evaluate(d.cloud);
    if (!header) {
      printHeader(a);
      header = true;
    }
    char label[160];
    std::snprintf(label, sizeof label, "%s (noise %.2f mm, floor %.1f mm, CPU %.2f s)", m.name,
                  1000 * r.value().noiseEstimateM, 1000 * r.value().minimumRadiusM, cpuSeconds);
    printRow(label, seconds, a);
    if (surfaces) surfaceTable.emplace_back(m.name, bySurface(d.cloud));
  }
  for (const auto& [name, file] : external) {
    std::ifstream in(file, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() != scans.cloud.pointCount() * 12) {
      std::fprintf(stderr, "%s: %zu bytes, expected %zu\n", file.c_str(), bytes.size(), scans.cloud.pointCount() * 12);
      return 1;
    }
    pcan::core::PointCloud c;
    c.normals.resize(scans.cloud.pointCount());
    std::memcpy(c.normals.data(), bytes.data(), bytes.size());
    printRow(name, 0.0, evaluate(c));
    if (surfaces) surfaceTable.emplace_back(name, bySurface(c));
  }
  printSurfaces(truth.value().truth, surfaceTable, scans.cloud.pointCount(), minSharePercent);
  return 0;
}
