// bench_one_click_quality: one-click object selection against the simulator's truth
// (docs/performance.md, "One click against truth"), with the time of each click.
//
//   bench_one_click_quality [--seeds 1,7,3] [--rows 1000] [--cols 2000] [--scans 3]
//                           [--mode smooth|cluster|both] [--object "ring 2"] [--verbose 1]
//                           [--every N] [--below Z] [--click ID]
//
// --object: that object alone, cluster mode; --verbose 1: each cluster click's recall and others.
// Cluster mode, instead of the six clicks: --every N clicks every Nth point of each object,
// --below Z every point of it under global height Z metres (the foot of a leg: --below 0.01; with
// --every N, those of every Nth point), --click ID that point alone; each also prints how many
// clicks took under 90 % of the object or 2 % others or more ("bad", of which under 10 % recall:
// a piece occlusion cuts off), and with --verbose 1 each bad click.
//
// For each room seed, simulates the furnished room as `pcannotate simulate --seed S` does,
// estimates normals as a PTX load does, clicks over the octree as the window and `pcannotate select
// object` do (issue 16; a k-d tree before), then prints per surface (walls, floor, ceiling, table
// top; smooth mode, the middle point and five seeded random points of the surface) and per object
// (chairs, cabinet, column, ball, rings; cluster mode, the same six clicks) the worst recall, the
// worst share of others in the selection and the slowest click.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "selection/cluster_selection.h"
#include "selection/object_selection.h"
#include "simulation/plane_recovery.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"
#include "spatial/octree.h"

namespace {

using namespace pcan;

struct Room {
  core::Dataset dataset;
  std::vector<std::uint32_t> instanceOfPoint;
  std::map<std::uint32_t, std::string> nameOfInstance;  // "wall 3", "floor", "table 1 top"
  std::vector<std::string> objectOfPoint;
};

Room simulateRoom(std::uint64_t seed, int scans, std::uint32_t rows, std::uint32_t cols) {
  const simulation::Scene scene = simulation::makeFurnishedRoom(seed);
  simulation::ScanSettings s;
  s.rows = rows;
  s.cols = cols;
  s.seed = seed;
  auto sim = simulation::simulateScans(scene, simulation::furnishedRoomScanners(scans, seed), s);
  Room r;
  r.instanceOfPoint = simulation::pointInstances(sim.value());
  std::map<std::uint32_t, std::string> objectOf;
  for (const auto& surface : scene.surfaces()) {
    objectOf[surface.instanceId] = surface.objectName;
    if (surface.className == "wall" || surface.className == "floor" || surface.className == "ceiling") {
      r.nameOfInstance[surface.instanceId] = surface.objectName;
    }
  }
  r.dataset = std::move(sim.value().dataset);
  (void)spatial::estimateNormals(r.dataset, spatial::NormalOptions{});
  r.objectOfPoint.resize(r.instanceOfPoint.size());
  std::map<std::uint32_t, std::size_t> tableCounts;
  for (std::size_t i = 0; i < r.instanceOfPoint.size(); ++i) {
    r.objectOfPoint[i] = objectOf[r.instanceOfPoint[i]];
    if (r.objectOfPoint[i] == "table 1") ++tableCounts[r.instanceOfPoint[i]];
  }
  // The table's largest surface is its top (the underside is hidden from scanners at 1.5 m).
  const auto top = std::max_element(tableCounts.begin(), tableCounts.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
  if (top != tableCounts.end()) r.nameOfInstance[top->first] = "table top";
  return r;
}

std::uint32_t middleOf(const core::PointCloud& cloud, const std::vector<std::uint32_t>& ids) {
  const auto at = [&](std::uint32_t i) {
    return Eigen::Vector3d(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
  };
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t i : ids) centroid += at(i);
  centroid /= static_cast<double>(ids.size());
  return *std::min_element(ids.begin(), ids.end(), [&](std::uint32_t a, std::uint32_t b) {
    return (at(a) - centroid).squaredNorm() < (at(b) - centroid).squaredNorm();
  });
}

// Where a test clicks an object or a surface: its middle point and five seeded random points of it.
std::vector<std::uint32_t> clicksOn(const core::PointCloud& cloud, const std::vector<std::uint32_t>& points,
                                    std::uint32_t randomSeed) {
  std::vector<std::uint32_t> clicks{middleOf(cloud, points)};
  std::mt19937 rng(randomSeed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  for (int k = 0; k < 5; ++k) clicks.push_back(points[pick(rng)]);
  return clicks;
}

struct Worst {
  double recall = 1, others = 0, ms = 0;
  std::uint32_t worstSeed = 0;
  void add(std::size_t hits, std::size_t truth, std::size_t selected, double clickMs, std::uint32_t seed) {
    const double r = static_cast<double>(hits) / static_cast<double>(truth);
    if (r < recall) recall = r, worstSeed = seed;
    others = std::max(others, 1.0 - static_cast<double>(hits) / static_cast<double>(selected));
    ms = std::max(ms, clickMs);
  }
};

template <typename Click>
Worst clickAll(const std::vector<std::uint32_t>& seeds, std::size_t truth, const Click& click) {
  Worst w;
  for (std::uint32_t seed : seeds) {
    const auto start = std::chrono::steady_clock::now();
    const auto [hits, selected] = click(seed);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    w.add(hits, truth, selected, ms, seed);
  }
  return w;
}

void printRow(std::uint64_t room, const std::string& name, std::size_t points, const Worst& w) {
  std::printf("| %llu | %s | %zu | %.3f | %.4f | %.0f | %u |\n", static_cast<unsigned long long>(room), name.c_str(),
              points, w.recall, w.others, w.ms, w.worstSeed);
}

void smoothSurfaces(std::uint64_t roomSeed, const Room& r, const spatial::Octree& tree) {
  const core::PointCloud& cloud = r.dataset.cloud;
  std::map<std::uint32_t, std::vector<std::uint32_t>> pointsOf;
  for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
    if (r.nameOfInstance.count(r.instanceOfPoint[i])) pointsOf[r.instanceOfPoint[i]].push_back(i);
  }
  for (const auto& [instance, points] : pointsOf) {
    const std::vector<std::uint32_t> seeds = clicksOn(cloud, points, static_cast<std::uint32_t>(roomSeed * 1000 + instance));
    const std::uint32_t want = instance;
    const Worst w = clickAll(seeds, points.size(), [&](std::uint32_t seed) {
      selection::SmoothGrowth growth;
      growth.octree = &tree;  // as the window grows: over the octree, its continuation from it too
      const auto s = selection::selectSmoothRegion(cloud, r.dataset.maps, tree, seed, growth).value();
      std::size_t hits = 0;
      for (std::uint32_t i : s) hits += r.instanceOfPoint[i] == want;
      return std::pair{hits, s.size()};
    });
    printRow(roomSeed, r.nameOfInstance.at(instance), points.size(), w);
  }
}

// Which points of an object cluster mode clicks, when not the six of clicksOn.
struct ClickChoice {
  std::size_t every = 0;  // every Nth point; 0: not
  double below = -1e9;    // every point under this global height, when set
  bool byHeight = false;
  std::int64_t click = -1;  // that point alone
  [[nodiscard]] bool exhaustive() const { return every > 0 || byHeight || click >= 0; }
};

void clusterObjects(std::uint64_t roomSeed, const Room& r, const spatial::Octree& tree, const std::string& only,
                    bool verbose, const ClickChoice& choice) {
  const core::PointCloud& cloud = r.dataset.cloud;
  const std::vector<std::string> objects{"chair 1", "chair 2", "chair 3", "cabinet 1",
                                         "column 1", "ball 1",  "ring 1",  "ring 2"};
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const std::string& object = objects[k];
    if (!only.empty() && object != only) continue;
    std::vector<std::uint32_t> points;
    for (std::uint32_t i = 0; i < cloud.pointCount(); ++i) {
      if (r.objectOfPoint[i] == object) points.push_back(i);
    }
    if (points.empty()) continue;
    std::vector<std::uint32_t> clicks;
    if (!choice.exhaustive()) {
      clicks = clicksOn(cloud, points, static_cast<std::uint32_t>(roomSeed * 1000 + 900 + k));
    } else if (choice.click >= 0) {
      clicks = {static_cast<std::uint32_t>(choice.click)};
    } else {
      for (std::size_t j = 0; j < points.size(); j += std::max<std::size_t>(choice.every, 1)) {
        if (!choice.byHeight || cloud.globalPosition(points[j]).z() < choice.below) clicks.push_back(points[j]);
      }
    }
    std::size_t bad = 0, lost = 0;
    const Worst w = clickAll(clicks, points.size(), [&](std::uint32_t seed) {
      const selection::ClusterSelection found = selection::selectCluster(cloud, tree, seed).value();
      const std::vector<std::uint32_t>& s = found.ids;
      std::size_t hits = 0;
      for (std::uint32_t i : s) hits += r.objectOfPoint[i] == object;
      const double recall = static_cast<double>(hits) / static_cast<double>(points.size());
      const bool isBad = recall < 0.9 || static_cast<double>(s.size() - hits) >= 0.02 * static_cast<double>(s.size());
      bad += isBad;
      lost += recall < 0.1;
      if (choice.click >= 0) {  // which of the object's surfaces the click took, of how many points
        std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> bySurface;
        for (std::uint32_t i : points) ++bySurface[r.instanceOfPoint[i]].second;
        for (std::uint32_t i : s) {
          if (r.objectOfPoint[i] == object) ++bySurface[r.instanceOfPoint[i]].first;
        }
        const Eigen::Vector3d p = cloud.globalPosition(seed);
        std::fprintf(stderr, "click %u at (%.3f %.3f %.3f) on surface %u\n", seed, p.x(), p.y(), p.z(),
                     r.instanceOfPoint[seed]);
        for (const auto& [surface, count] : bySurface) {
          std::fprintf(stderr, "  surface %u: %zu of %zu\n", surface, count.first, count.second);
        }
        // How far the object's nearest point left out lies from the selection: a piece the scans
        // cut off lies beyond the growth's gaps (5 cm, 25 cm where sparse). Of those off the floor
        // and the ceiling (2.8 m) by more than the plane distance, which the growth sets aside.
        std::vector<char> in(cloud.pointCount(), 0);
        for (std::uint32_t i : s) in[i] = 1;
        double gap = 1e9;
        std::uint32_t nearest = 0;
        for (std::uint32_t i : points) {
          const double z = cloud.globalPosition(i).z();
          if (in[i] || z <= 0.02 || z >= 2.78) continue;
          for (std::uint32_t j : s) {
            const double d = (cloud.globalPosition(i) - cloud.globalPosition(j)).norm();
            if (d < gap) gap = d, nearest = i;
          }
        }
        const Eigen::Vector3d q = cloud.globalPosition(nearest);
        std::fprintf(stderr, "  nearest point left out: %u at (%.3f %.3f %.3f) on surface %u, %.3f m away\n", nearest,
                     q.x(), q.y(), q.z(), r.instanceOfPoint[nearest], gap);
        // Each plane set aside, the click's height over it and the object's points within 2 cm.
        for (const Eigen::Vector4d& plane : found.removedPlanes) {
          const auto height = [&](std::uint32_t i) { return plane.head<3>().dot(cloud.globalPosition(i)) + plane.w(); };
          std::map<std::uint32_t, std::size_t> within;
          for (std::uint32_t i : points) {
            if (std::abs(height(i)) <= 0.02) ++within[r.instanceOfPoint[i]];
          }
          std::fprintf(stderr,
                       "  plane (%.3f %.3f %.3f %.3f), the click %.4f over it; the object's points within 2 cm:",
                       plane.x(), plane.y(), plane.z(), plane.w(), height(seed));
          for (const auto& [surface, count] : within) std::fprintf(stderr, " %u: %zu", surface, count);
          std::fprintf(stderr, "\n");
        }
      }
      if (choice.exhaustive()) {
        if (verbose && isBad) {
          std::fprintf(stderr, "room %llu %s click %u: recall %.3f, %zu others\n",
                       static_cast<unsigned long long>(roomSeed), object.c_str(), seed, recall, s.size() - hits);
        }
      } else if (verbose) {
        std::fprintf(stderr, "%s click %u: recall %.3f, %zu others\n", object.c_str(), seed,
                     static_cast<double>(hits) / static_cast<double>(points.size()), s.size() - hits);
      }
      return std::pair{hits, s.size()};
    });
    printRow(roomSeed, object, points.size(), w);
    if (choice.exhaustive()) {
      std::printf("|   | %s: %zu clicks, %zu bad (%zu under 0.1) |\n", object.c_str(), clicks.size(), bad, lost);
    }
  }
}

std::vector<std::uint64_t> parseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) seeds.push_back(std::stoull(item));
  return seeds;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::uint64_t> rooms{1, 7, 3};
  std::uint32_t rows = 1000, cols = 2000;
  int scans = 3;
  std::string only;     // one object, cluster mode alone
  std::string mode = "both";
  bool verbose = false;  // every cluster click to stderr
  ClickChoice choice;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--seeds") rooms = parseSeeds(value);
    else if (flag == "--rows") rows = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--cols") cols = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--scans") scans = std::stoi(value);
    else if (flag == "--object") only = value;
    else if (flag == "--mode") mode = value;
    else if (flag == "--verbose") verbose = value == "1";
    else if (flag == "--every") choice.every = std::stoul(value);
    else if (flag == "--below") choice.below = std::stod(value), choice.byHeight = true;
    else if (flag == "--click") choice.click = std::stoll(value);
    else {
      std::fprintf(stderr, "usage: bench_one_click_quality [--seeds 1,7,3] [--rows R] [--cols C] [--scans N] [--mode smooth|cluster|both]\n"
                           "       [--object NAME] [--verbose 1] [--every N] [--below Z] [--click ID]\n");
      return 2;
    }
  }
  std::printf("| room | surface or object | points | worst recall | worst others | slowest click ms | worst seed |\n");
  std::printf("|---:|---|---:|---:|---:|---:|---:|\n");
  for (std::uint64_t seed : rooms) {
    const Room r = simulateRoom(seed, scans, rows, cols);
    const spatial::Octree tree(r.dataset.cloud);  // the window's neighbour index since issue 16
    if (only.empty() && !choice.exhaustive() && mode != "cluster") smoothSurfaces(seed, r, tree);
    if (mode != "smooth") clusterObjects(seed, r, tree, only, verbose, choice);
  }
  return 0;
}
