// bench_octree_peers: our Octree against PCL's OctreePointCloudSearch on the same points, in one
// program with one clock (docs/performance.md). Built only with -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_octree_peers [--points N] [--runs R] [--resolutions 0.05,0.1,...]
//
// Input: the seeded scene of bench/octree_scene.h with N points (default 5 M), and the box of
// sceneBoxOfScale grown until it holds about 100 k of them (found with our octree, untimed).
// Contestants:
//   pcan           Octree(cloud) (both cores), then boxQuery
//   pcl RES        OctreePointCloudSearch<PointXYZ>(RES): setInputCloud + addPointsFromInputCloud
//                  (one core: PCL's octree has no parallel build), then boxSearch
//   pcl+bbox RES   the same after defineBoundingBox() (PCL's own min/max scan, timed), so the tree
//                  need not grow its root while points arrive
//   scan           no index: Aabb::contains on every point, both cores (tbb::parallel_reduce), as
//                  the floor under any index's build + one query
// The copy of our positions into a pcl::PointCloud<PointXYZ> is not timed (PCL programs hold one).
// Build: best of R builds. Query: best of R rounds of 20 queries each, per query. Both answers are
// compared as sorted id lists and the program fails if they differ. Prints a Markdown table.
#include <pcl/octree/octree_search.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "octree_scene.h"
#include "peers/pcl_cloud.h"
#include "spatial/octree.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::size_t points = 5'000'000;
  int runs = 5;
  std::vector<double> resolutions{0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0};
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--points") {
      o.points = std::stoul(value);
    } else if (flag == "--runs") {
      o.runs = std::max(1, std::stoi(value));
    } else if (flag == "--resolutions") {
      o.resolutions.clear();
      for (std::size_t at = 0; at < value.size();) {
        const std::size_t comma = std::min(value.find(',', at), value.size());
        o.resolutions.push_back(std::stod(value.substr(at, comma - at)));
        at = comma + 1;
      }
    } else {
      return false;
    }
  }
  return argc % 2 == 1;
}

double seconds(const std::function<void()>& work) {
  const auto start = Clock::now();
  work();
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Best of `runs` rounds of `perRound` calls, per call.
double bestSeconds(int runs, int perRound, const std::function<void()>& work) {
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    best = std::min(best, seconds([&] {
                            for (int k = 0; k < perRound; ++k) work();
                          }) / perRound);
  }
  return best;
}

struct Row {
  std::string name;
  double pointsPerLeaf, buildS, queryS;
};

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) {
    std::fprintf(stderr, "usage: bench_octree_peers [--points N] [--runs R] [--resolutions 0.05,0.1,...]\n");
    return 2;
  }
  constexpr int kQueriesPerRound = 20;
  const pcan::core::PointCloud cloud = pcan::bench::makeOctreeScene(options.points);
  std::vector<std::uint32_t> ours;
  const pcan::spatial::Aabb box = [&] {
    const pcan::spatial::Octree tree(cloud);
    return pcan::bench::sceneBoxOfScale(pcan::bench::bisectScale(100'000, [&](double s) {
      tree.boxQuery(pcan::bench::sceneBoxOfScale(s), ours);
      return ours.size();
    }));
  }();

  std::vector<Row> rows;
  {
    const double buildS = bestSeconds(options.runs, 1, [&] { pcan::spatial::Octree tree(cloud); });
    const pcan::spatial::Octree tree(cloud);
    const double queryS = bestSeconds(options.runs, kQueriesPerRound, [&] { tree.boxQuery(box, ours); });
    const auto leaves =
        std::count_if(tree.nodes().begin(), tree.nodes().end(), [](const auto& n) { return n.isLeaf(); });
    rows.push_back({"pcan", static_cast<double>(cloud.pointCount()) / static_cast<double>(leaves), buildS, queryS});
  }
  std::vector<std::uint32_t> expected = ours;
  std::sort(expected.begin(), expected.end());

  const pcl::PointCloud<pcl::PointXYZ>::Ptr pclCloud = pcan::bench::toPclCloud(cloud);
  using PclOctree = pcl::octree::OctreePointCloudSearch<pcl::PointXYZ>;
  for (const bool withBox : {false, true}) {
    for (const double resolution : options.resolutions) {
      const auto build = [&](PclOctree& tree) {
        tree.setInputCloud(pclCloud);
        if (withBox) tree.defineBoundingBox();
        tree.addPointsFromInputCloud();
      };
      const double buildS = bestSeconds(options.runs, 1, [&] {
        PclOctree tree(resolution);
        build(tree);
      });
      PclOctree tree(resolution);
      build(tree);
      pcl::Indices found;
      const double queryS =
          bestSeconds(options.runs, kQueriesPerRound, [&] { tree.boxSearch(box.min, box.max, found); });
      const std::string name = (withBox ? "pcl+bbox " : "pcl ") + std::to_string(resolution).substr(0, 4) + " m";
      std::sort(found.begin(), found.end());
      if (!std::equal(found.begin(), found.end(), expected.begin(), expected.end())) {
        std::fprintf(stderr, "%s found %zu points, pcan %zu: the answers differ\n", name.c_str(), found.size(),
                     expected.size());
        return 1;
      }
      rows.push_back(
          {name, static_cast<double>(cloud.pointCount()) / static_cast<double>(tree.getLeafCount()), buildS, queryS});
    }
  }

  {
    using Ids = std::vector<std::uint32_t>;
    Ids found;
    const auto scan = [&] {
      found = tbb::parallel_reduce(
          tbb::blocked_range<std::uint32_t>(0, static_cast<std::uint32_t>(cloud.pointCount()), 1 << 16), Ids{},
          [&](const tbb::blocked_range<std::uint32_t>& r, Ids part) {
            for (std::uint32_t i = r.begin(); i < r.end(); ++i) {
              const auto& p = cloud.positions[i];
              if (box.contains({p.x, p.y, p.z})) part.push_back(i);
            }
            return part;
          },
          [](Ids a, const Ids& b) {
            a.insert(a.end(), b.begin(), b.end());
            return a;
          });
    };
    const double queryS = bestSeconds(options.runs, 4, scan);
    if (found != expected) {
      std::fprintf(stderr, "the scan found %zu points, pcan %zu: the answers differ\n", found.size(), expected.size());
      return 1;
    }
    rows.push_back({"scan (no index)", static_cast<double>(cloud.pointCount()), 0.0, queryS});
  }

  const Row& pcan = rows.front();
  const auto fastest = std::min_element(rows.begin() + 1, rows.end() - 1, [](const Row& a, const Row& b) {
    return a.buildS + a.queryS < b.buildS + b.queryS;
  });
  std::printf("%zu points, box query holding %zu of them (PCL's answers equal ours)\n\n", cloud.pointCount(),
              expected.size());
  std::printf(
      "| octree | points per leaf | build s | box query ms | build + query s | other / pcan, build + query "
      "| other / pcan, query | build + 100 queries s | other / pcan, build + 100 queries |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  const double pcanHundred = pcan.buildS + 100 * pcan.queryS;
  for (const Row& r : rows) {
    const double hundred = r.buildS + 100 * r.queryS;
    std::printf("| %s%s | %.1f | %.3f | %.3f | %.3f | %.1f | %.1f | %.3f | %.1f |\n", r.name.c_str(),
                &r == &*fastest ? " (fastest PCL)" : "", r.pointsPerLeaf, r.buildS, r.queryS * 1e3, r.buildS + r.queryS,
                (r.buildS + r.queryS) / (pcan.buildS + pcan.queryS), r.queryS / pcan.queryS, hundred,
                hundred / pcanHundred);
  }
  return 0;
}
