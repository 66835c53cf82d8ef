// bench_selection_peers: sphere and box selections of about 200 000 of 5 M points, ours against
// PCL's OctreePointCloudSearch (radiusSearch, boxSearch) and raw nanoflann 1.4.3 (radiusSearch),
// on the same points in one program (issue 4; docs/performance.md). Built only with
// -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_selection_peers [--points N] [--runs R]
//
// Every index is built once, untimed (the GUI keeps its index); what is timed is one query, best
// of R rounds of 10, with what each returns: ours sorted ids (selection::selectSphere/selectBox,
// through spatial::Octree), PCL and nanoflann their own unsorted lists. Every answer is compared
// with ours as a sorted id list and the program fails if one differs.
#include <pcl/octree/octree_search.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <nanoflann.hpp>
#include <string>
#include <vector>

#include "octree_scene.h"
#include "peers/pcl_cloud.h"
#include "selection/shape_selection.h"

namespace {

using Clock = std::chrono::steady_clock;

double bestPerQuery(int runs, const std::function<void()>& query) {
  constexpr int kPerRound = 10;
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    const auto start = Clock::now();
    for (int i = 0; i < kPerRound; ++i) query();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count() / kPerRound);
  }
  return best;
}

struct CloudAdaptor {
  const pcan::core::PointCloud* cloud;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return cloud->pointCount(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    const auto& p = cloud->positions[i];
    return dim == 0 ? p.x : (dim == 1 ? p.y : p.z);
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Nanoflann = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor,
                                                      3, std::uint32_t>;

bool sameIds(std::vector<std::uint32_t> found, const std::vector<std::uint32_t>& expected) {
  std::sort(found.begin(), found.end());
  return found == expected;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t points = 5'000'000;
  int runs = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--points") points = std::stoul(argv[i + 1]);
    if (flag == "--runs") runs = std::max(1, std::stoi(argv[i + 1]));
  }
  using namespace pcan;
  const core::PointCloud cloud = bench::makeOctreeScene(points);
  const spatial::Octree ours(cloud);
  const Eigen::Vector3d centre(10, 6, 0);
  // Bisection lands the radius on a point; 0.1 mm more keeps every index off that tie (PCL compares
  // distances in its own precision).
  const double radius = 1e-4 + 12.0 * bench::bisectScale(200'000, [&](double s) {
                                 return selection::selectSphere(ours, cloud, centre, 12.0 * s).size();
                               });
  const spatial::Aabb box = bench::sceneBoxOfScale(bench::bisectScale(200'000, [&](double s) {
    const auto b = bench::sceneBoxOfScale(s);
    return selection::selectBox(ours, cloud, b.min.cast<double>(), b.max.cast<double>()).size();
  }));
  std::vector<std::uint32_t> sphereIds, boxIds;
  const double oursSphere =
      bestPerQuery(runs, [&] { sphereIds = selection::selectSphere(ours, cloud, centre, radius); });
  const double oursBox = bestPerQuery(
      runs, [&] { boxIds = selection::selectBox(ours, cloud, box.min.cast<double>(), box.max.cast<double>()); });
  std::printf("%zu points; sphere of radius %.3f m holds %zu, box holds %zu\n\n", cloud.pointCount(), radius,
              sphereIds.size(), boxIds.size());
  std::printf("| index | sphere query ms | box query ms | sphere: other / ours | box: other / ours |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  std::printf("| pcan (octree, sorted ids) | %.3f | %.3f | 1.0 | 1.0 |\n", oursSphere * 1e3, oursBox * 1e3);

  const pcl::PointCloud<pcl::PointXYZ>::Ptr pclCloud = bench::toPclCloud(cloud);
  for (const double resolution : {0.1, 0.2, 0.5, 1.0}) {
    pcl::octree::OctreePointCloudSearch<pcl::PointXYZ> tree(resolution);
    tree.setInputCloud(pclCloud);
    tree.addPointsFromInputCloud();
    pcl::Indices found;
    std::vector<float> distances;
    const pcl::PointXYZ c(static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                          static_cast<float>(centre.z()));
    const double sphere = bestPerQuery(runs, [&] { tree.radiusSearch(c, radius, found, distances); });
    if (!sameIds({found.begin(), found.end()}, sphereIds)) {
      std::fprintf(stderr, "PCL %.1f m: radiusSearch found %zu points, ours %zu\n", resolution, found.size(),
                   sphereIds.size());
      return 1;
    }
    const double boxS = bestPerQuery(runs, [&] { tree.boxSearch(box.min, box.max, found); });
    if (!sameIds({found.begin(), found.end()}, boxIds)) {
      std::fprintf(stderr, "PCL %.1f m: boxSearch found %zu points, ours %zu\n", resolution, found.size(),
                   boxIds.size());
      return 1;
    }
    std::printf("| PCL octree %.1f m | %.3f | %.3f | %.1f | %.1f |\n", resolution, sphere * 1e3, boxS * 1e3,
                sphere / oursSphere, boxS / oursBox);
  }

  const CloudAdaptor adaptor{&cloud};
  Nanoflann kd(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  kd.buildIndex();
  std::vector<std::pair<std::uint32_t, float>> matches;
  const float q[3] = {static_cast<float>(centre.x()), static_cast<float>(centre.y()), static_cast<float>(centre.z())};
  // nanoflann keeps points strictly inside the squared radius; the next float up makes it "<=".
  const float limit = std::nextafter(static_cast<float>(radius * radius), 1e30f);
  const double nano =
      bestPerQuery(runs, [&] { kd.radiusSearch(q, limit, matches, nanoflann::SearchParams(32, 0.0f, false)); });
  std::vector<std::uint32_t> ids;
  for (const auto& m : matches) ids.push_back(m.first);
  if (!sameIds(ids, sphereIds)) {
    std::fprintf(stderr, "nanoflann radiusSearch found %zu points, ours %zu\n", ids.size(), sphereIds.size());
    return 1;
  }
  std::printf("| nanoflann k-d tree (radius only) | %.3f | - | %.1f | - |\n", nano * 1e3, nano / oursSphere);
  return 0;
}
