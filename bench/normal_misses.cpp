// bench_normal_misses: where the grid normals of a simulated room miss (issue 12). Simulates the
// room in memory (as `pcannotate simulate`), estimates normals, and for every planar surface with
// over 1 % of the points tells its share within 10 degrees of the truth, then splits its points
// and its misses (over 10 degrees) by their distance in pixels to another surface or an invalid
// pixel in the truth image (and, within 1 pixel of one, by what lies beside), by range and by the
// cosine between beam and normal (docs/performance.md, "After the local floor").
//
//   bench_normal_misses [--seed S] [--rows R] [--cols C] [--k K] [--min-radius M] [--surface NAME]
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/primitive_geometry.h"
#include "simulation/normal_accuracy.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "simulation/truth_files.h"
#include "spatial/normal_estimation.h"

namespace {

using namespace pcan;

constexpr int kMaxReach = 8;

// Chebyshev distance in pixels to the nearest pixel of another instance (or invalid), up to kMaxReach.
int edgeDistance(const core::Array<std::uint32_t>& ids, std::uint32_t rows, std::uint32_t cols, int r, int c) {
  const std::uint32_t own = ids[std::uint64_t(c) * rows + static_cast<std::uint64_t>(r)];
  for (int d = 1; d <= kMaxReach; ++d) {
    for (int dc = -d; dc <= d; ++dc) {
      for (int dr = -d; dr <= d; ++dr) {
        if (std::max(std::abs(dr), std::abs(dc)) != d) continue;
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || rr >= static_cast<int>(rows)) continue;
        const int wc = (cc + static_cast<int>(cols)) % static_cast<int>(cols);
        if (ids[std::uint64_t(wc) * rows + static_cast<std::uint64_t>(rr)] != own) return d - 1;
      }
    }
  }
  return kMaxReach;
}

// The instance of the nearest other pixel within 2 pixels (kNoInstance: invalid), or own when none.
std::uint32_t nearestOther(const core::Array<std::uint32_t>& ids, std::uint32_t rows, std::uint32_t cols, int r, int c) {
  const std::uint32_t own = ids[std::uint64_t(c) * rows + static_cast<std::uint64_t>(r)];
  for (int d = 1; d <= 2; ++d) {
    for (int dc = -d; dc <= d; ++dc) {
      for (int dr = -d; dr <= d; ++dr) {
        const int rr = r + dr;
        if (rr < 0 || rr >= static_cast<int>(rows)) continue;
        const int wc = (c + dc + static_cast<int>(cols)) % static_cast<int>(cols);
        const std::uint32_t id = ids[std::uint64_t(wc) * rows + static_cast<std::uint64_t>(rr)];
        if (id != own) return id;
      }
    }
  }
  return own;
}

struct Bins {
  struct Count {
    std::size_t points = 0, misses = 0, wrong = 0;  // all, over 10 degrees, over 60 degrees
  };
  std::map<int, Count> counts;
  void add(int bin, double degrees) {
    Count& c = counts[bin];
    ++c.points;
    c.misses += degrees > 10 ? 1 : 0;
    c.wrong += degrees > 60 ? 1 : 0;
  }
  void print(const char* title, std::size_t allMisses, const std::function<std::string(int)>& label) const {
    std::printf("  %s\n", title);
    for (const auto& [bin, c] : counts) {
      std::printf("    %-14s points %8zu  misses %7zu (%5.2f %% of the bin, %5.1f %% of the misses), over 60: %zu\n",
                  label(bin).c_str(), c.points, c.misses, 100.0 * double(c.misses) / double(c.points),
                  allMisses ? 100.0 * double(c.misses) / double(allMisses) : 0.0, c.wrong);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 7;
  std::uint32_t rows = 1000, cols = 2000;
  int k = 16;
  std::optional<double> minRadius;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--seed") seed = std::stoull(value);
    if (flag == "--rows") rows = static_cast<std::uint32_t>(std::stoul(value));
    if (flag == "--cols") cols = static_cast<std::uint32_t>(std::stoul(value));
    if (flag == "--k") k = std::stoi(value);
    if (flag == "--min-radius") minRadius = std::stod(value);
    if (flag == "--surface") only = value;
  }
  simulation::ScanSettings settings;
  settings.rows = rows;
  settings.cols = cols;
  settings.seed = seed;
  const simulation::Scene scene = simulation::makeFurnishedRoom(seed);
  const auto poses = simulation::furnishedRoomScanners(3, seed);
  auto scans = simulation::simulateScans(scene, poses, settings);
  if (!scans) return 1;
  std::vector<simulation::TruthScan> files(poses.size());
  const simulation::Truth truth = simulation::describeTruth(scene, poses, settings, files);
  simulation::SimulatedScans& s = scans.value();
  spatial::NormalOptions o;
  o.neighbourCount = k;
  o.minimumRadius = minRadius;
  auto r = spatial::estimateNormals(s.dataset, o);
  if (!r) return 1;
  const core::PointCloud& cloud = s.dataset.cloud;
  std::printf("%zu points, noise %.2f mm, floor %.1f mm\n", cloud.pointCount(), 1000 * r.value().noiseEstimateM,
              1000 * r.value().minimumRadiusM);
  const auto stats = simulation::evaluateNormalsBySurface(cloud, cloud.normals, truth, s.pixelInstances);
  for (const auto& st : stats) {
    const simulation::TruthInstance* t = truth.find(st.instance);
    if (t->primitive.type != core::PrimitiveType::Plane || st.points * 100 <= cloud.pointCount()) continue;
    if (!only.empty() && t->objectName != only) {
      std::printf("%s: %zu points, %.2f %% within 10, %.3f %% beyond 60\n", t->objectName.c_str(), st.points,
                  100 * st.within10Deg, 100 * st.beyond60Deg);
      continue;
    }
    std::map<std::string, Bins::Count> byNeighbour;
    Bins byEdge, byRange, byFacing, interiorByRange, interiorByFacing, byScan;
    std::size_t misses = 0;
    for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
      const std::size_t scan = cloud.scanIndex[i];
      const simulation::TruthScan& ts = truth.scans[scan];
      const auto& ids = s.pixelInstances[scan];
      const int row = static_cast<int>(cloud.row[i]), col = static_cast<int>(cloud.col[i]);
      if (ids[std::uint64_t(col) * ts.rows + static_cast<std::uint64_t>(row)] != st.instance) continue;
      const Eigen::Vector3d p = cloud.globalPosition(i);
      const Eigen::Vector3d truthNormal = core::primitiveNormalAt(t->primitive, p).normalized();
      const Eigen::Vector3d n(cloud.normals[i].x, cloud.normals[i].y, cloud.normals[i].z);
      const double deg = std::acos(std::min(1.0, std::abs(n.normalized().dot(truthNormal)))) * 180 / std::numbers::pi;
      const bool miss = deg > 10;
      misses += miss ? 1 : 0;
      const Eigen::Vector3d beam = p - ts.position;
      const double range = beam.norm();
      const double facing = std::abs(beam.dot(truthNormal)) / range;
      const int edge = edgeDistance(ids, ts.rows, ts.cols, row, col);
      byEdge.add(edge, deg);
      const int rangeBin = static_cast<int>(std::floor(range * 2));  // half metres
      byRange.add(rangeBin, deg);
      const int facingBin = static_cast<int>(std::floor(facing * 10));
      byFacing.add(facingBin, deg);
      byScan.add(static_cast<int>(scan), deg);
      if (edge <= 1) {
        const std::uint32_t other = nearestOther(ids, ts.rows, ts.cols, row, col);
        const simulation::TruthInstance* beside = truth.find(other);
        Bins::Count& c = byNeighbour[beside ? beside->objectName + " #" + std::to_string(other) : "invalid"];
        ++c.points;
        c.misses += deg > 10 ? 1 : 0;
        c.wrong += deg > 60 ? 1 : 0;
      }
      if (edge >= 4) {
        interiorByRange.add(rangeBin, deg);
        interiorByFacing.add(facingBin, deg);
      }
    }
    std::printf("%s (instance %u): %zu points, %.2f %% within 10, %.3f %% beyond 60, %zu misses\n",
                t->objectName.c_str(), st.instance, st.points, 100 * st.within10Deg, 100 * st.beyond60Deg, misses);
    byEdge.print("by pixels to another surface (8: 8 or more)", misses, [](int b) { return std::to_string(b) + " px"; });
    std::printf("  within 1 px of an edge, by the other side\n");
    for (const auto& [name, n] : byNeighbour) {
      if (n.misses * 100 < misses) continue;
      std::printf("    %-24s points %7zu  misses %6zu, over 60: %zu\n", name.c_str(), n.points, n.misses, n.wrong);
    }
    byScan.print("by scan", misses, [](int b) { return "scan " + std::to_string(b); });
    auto rangeLabel = [](int b) {
      char l[32];
      std::snprintf(l, sizeof l, "%.1f-%.1f m", b / 2.0, (b + 1) / 2.0);
      return std::string(l);
    };
    auto facingLabel = [](int b) {
      char l[32];
      std::snprintf(l, sizeof l, "cos %.1f-%.1f", b / 10.0, (b + 1) / 10.0);
      return std::string(l);
    };
    byRange.print("by range", misses, rangeLabel);
    byFacing.print("by facing", misses, facingLabel);
    interiorByRange.print("4 px or more from an edge, by range", misses, rangeLabel);
    interiorByFacing.print("4 px or more from an edge, by facing", misses, facingLabel);
  }
  return 0;
}
