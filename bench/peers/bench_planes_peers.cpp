// bench_planes_peers: global plane detection on the simulated furnished room, ours against CGAL's
// Efficient RANSAC as it is, Open3D's SegmentPlane and PCL's SACSegmentation, the last two applied
// repeatedly until fewer than 1 % of the points remain (the way users of those libraries do it),
// and CloudCompare's RANSAC plugin from its command line,
// in one program with one clock (docs/performance.md). Built only with -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_planes_peers [--rows R --cols C] [--scans S] [--peers 0|1] [--distance M] [--region-growing 0|1]
//                      [--cloudcompare 0|1] [--runs N]
//
// Input: S scans (default 3) of R x C pixels (default 420 x 840: about 1 M points) of the room,
// with our normals (untimed; every contestant gets the same points and normals, converted into
// its own cloud type before its clock starts). Quality: for every planar surface of the truth
// holding more than 1 % of the points, the detected plane holding most of it
// (simulation/plane_recovery.h); reported: planes found, surfaces recovered (precision and recall
// >= 0.95), worst precision, worst recall, worst normal angle, coverage.
// Every method gets the same distance threshold, --distance (default 0.02 m): our epsilon and
// CGAL's, CloudCompare's EPSILON_ABSOLUTE, Open3D's and PCL's distance threshold; the other
// settings are each method's own (CGAL's and CloudCompare's cluster epsilon, minimum points and
// normal deviation: 1 % of the diagonal, 1 % of the points, 25.84 degrees; Open3D and PCL 3 points
// a sample and 1 000 iterations a plane, stopping when a plane holds fewer than 1 % of the
// points). Ours and CGAL's are also run at their own default epsilon (1 % of the diagonal),
// marked so. Each method runs --runs times (default 3): the median wall time, the CPU time of that
// run (over the wall time: the threads it kept busy), and the quality of that run.
#include <open3d/geometry/PointCloud.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <CGAL/version.h>
#include <open3d/Open3DConfig.h>
#include <pcl/pcl_config.h>
#include <sys/resource.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <functional>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/ply/ply_reader.h"
#include "io/ply/ply_writer.h"
#include "spatial/kd_tree.h"

#include "peers/pcl_cloud.h"
#include "segmentation/plane_detection.h"
#include "simulation/plane_recovery.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "spatial/normal_estimation.h"

namespace {

using namespace pcan;
using Clock = std::chrono::steady_clock;

struct Options {
  std::uint32_t rows = 420, cols = 840;
  int scans = 3;
  bool peers = true, regionGrowing = false, cloudCompare = true;
  double distance = 0.02;
  int runs = 3;
};

struct Planes {
  std::vector<Eigen::Vector3d> normals;
  std::vector<std::vector<std::uint32_t>> inliers;
};

// Seconds of CPU this process (and its finished children) has used so far.
double cpuSeconds() {
  double total = 0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    getrusage(who, &u);
    total += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
             1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  return total;
}

struct Run {
  double wall = 0, cpu = 0;
  Planes planes;
};

// Runs `method` `runs` times; the run of median wall time. `method` returns its planes and may
// set the wall and CPU times itself (CloudCompare: minus its load).
Run medianRun(int runs, const std::function<Planes(double& wall, double& cpu)>& method) {
  std::vector<Run> all;
  for (int r = 0; r < runs; ++r) {
    Run one;
    const double cpu = cpuSeconds();
    const auto t = Clock::now();
    one.wall = one.cpu = -1;
    one.planes = method(one.wall, one.cpu);
    if (one.wall < 0) one.wall = std::chrono::duration<double>(Clock::now() - t).count();
    if (one.cpu < 0) one.cpu = cpuSeconds() - cpu;
    all.push_back(std::move(one));
  }
  std::sort(all.begin(), all.end(), [](const Run& a, const Run& b) { return a.wall < b.wall; });
  return std::move(all[all.size() / 2]);
}

void report(const char* who, const Run& run, const simulation::Scene& scene,
            const std::vector<std::uint32_t>& instances) {
  const Planes& p = run.planes;
  const double s = run.wall;
  std::vector<simulation::PlaneFound> found;
  std::size_t on = 0;
  for (std::size_t k = 0; k < p.normals.size(); ++k) {
    found.push_back({p.normals[k], p.inliers[k]});
    on += p.inliers[k].size();
  }
  const auto scores = simulation::scorePlanes(scene, instances, found);
  double precision = 1, recall = 1, angle = 0;
  std::size_t recovered = 0;
  for (const auto& r : scores) {
    precision = std::min(precision, r.precision);
    recall = std::min(recall, r.recall);
    angle = std::max(angle, r.angleDeg);
    recovered += r.precision >= 0.95 && r.recall >= 0.95;
  }
  std::printf("| %s | %.2f | %.1f | %zu | %zu of %zu | %.4f | %.4f | %.3f | %.3f |\n", who, s, run.cpu / s,
              p.normals.size(), recovered, scores.size(), precision, recall, angle,
              static_cast<double>(on) / static_cast<double>(instances.size()));
}

Planes ours(const core::PointCloud& cloud, bool refine, std::optional<double> epsilon,
           segmentation::PlaneMethod method = segmentation::PlaneMethod::EfficientRansac) {
  segmentation::PlaneDetectionOptions o;
  o.refine = refine;
  o.method = method;
  o.epsilonM = epsilon;
  auto d = segmentation::detectPlanes(cloud, {}, o);
  Planes p;
  for (auto& plane : d.value().planes) {
    p.normals.push_back(plane.normal);
    p.inliers.push_back(std::move(plane.inliers));
  }
  return p;
}

open3d::geometry::PointCloud toOpen3d(const core::PointCloud& cloud) {
  open3d::geometry::PointCloud pc;
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    pc.points_.emplace_back(cloud.positions[i].x, cloud.positions[i].y, cloud.positions[i].z);
  }
  return pc;
}

// `pc` is the cloud as toOpen3d made it (a copy: the loop takes each plane's points out of it).
Planes open3dRepeated(open3d::geometry::PointCloud pc, double distance) {
  std::vector<std::uint32_t> ids(pc.points_.size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i);
  const std::size_t pointCount = ids.size();
  Planes p;
  const std::size_t floor = pointCount / 100;
  while (pc.points_.size() >= floor && pc.points_.size() >= 3) {
    const auto [model, inliers] = pc.SegmentPlane(distance, 3, 1000);
    if (inliers.size() < floor) break;
    p.normals.emplace_back(model.x(), model.y(), model.z());
    std::vector<std::uint32_t> mine;
    for (std::size_t i : inliers) mine.push_back(ids[i]);
    std::sort(mine.begin(), mine.end());
    p.inliers.push_back(std::move(mine));
    std::vector<char> taken(pc.points_.size(), 0);
    for (std::size_t i : inliers) taken[i] = 1;
    std::vector<std::uint32_t> keptIds;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!taken[i]) keptIds.push_back(ids[i]);
    }
    pc = *pc.SelectByIndex(inliers, true);
    ids.swap(keptIds);
  }
  return p;
}

// `pc` as bench::toPclCloud made it (not changed: the loop works on copies).
Planes pclRepeated(pcl::PointCloud<pcl::PointXYZ>::ConstPtr pc, double distance) {
  std::vector<std::uint32_t> ids(pc->size());
  for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::uint32_t>(i);
  const std::size_t pointCount = ids.size();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(1000);
  Planes p;
  const std::size_t floor = pointCount / 100;
  while (pc->size() >= floor && pc->size() >= 3) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coefficients;
    seg.setInputCloud(pc);
    seg.segment(*inliers, coefficients);
    if (inliers->indices.size() < floor || coefficients.values.size() < 4) break;
    p.normals.emplace_back(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
    std::vector<std::uint32_t> mine;
    std::vector<char> taken(pc->size(), 0);
    for (int i : inliers->indices) {
      mine.push_back(ids[static_cast<std::size_t>(i)]);
      taken[static_cast<std::size_t>(i)] = 1;
    }
    std::sort(mine.begin(), mine.end());
    p.inliers.push_back(std::move(mine));
    auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<std::uint32_t> keptIds;
    for (std::size_t i = 0; i < pc->size(); ++i) {
      if (taken[i]) continue;
      rest->push_back((*pc)[i]);
      keptIds.push_back(ids[i]);
    }
    pc = rest;
    ids.swap(keptIds);
  }
  return p;
}

// CloudCompare's RANSAC plugin (Schnabel's own code) from its command line, on the same points and
// normals written as a PLY (before the clock), with epsilon `epsilon` and our other defaults
// (bitmap epsilon 1 % of the diagonal, 1 % of the points, 25.84 degrees, probability 0.05); its
// time is the run's minus a run that only loads the file. Each plane comes back as a PLY
// sub-cloud, matched to our points by position.
const std::filesystem::path& cloudCompareDir() {
  static const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pcan-planes-cloudcompare";
  return dir;
}

void writeForCloudCompare(const core::PointCloud& cloud) {
  std::filesystem::remove_all(cloudCompareDir());
  std::filesystem::create_directories(cloudCompareDir());
  (void)io::writePly((cloudCompareDir() / "room.ply").string(), cloud);
}

double diagonal(const core::PointCloud& cloud) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const auto& p : cloud.positions) {
    lo = lo.cwiseMin(Eigen::Vector3f(p.x, p.y, p.z));
    hi = hi.cwiseMax(Eigen::Vector3f(p.x, p.y, p.z));
  }
  return static_cast<double>((hi - lo).norm());
}

Planes cloudCompare(const core::PointCloud& cloud, double epsilon, double& seconds, double& cpu) {
  namespace fs = std::filesystem;
  const fs::path& dir = cloudCompareDir();
  fs::remove_all(dir / "out");
  fs::create_directories(dir / "out");
  const std::string ply = (dir / "room.ply").string();
  const double bitmapEpsilon = 0.01 * diagonal(cloud);
  const std::string cc = "QT_QPA_PLATFORM=offscreen CloudCompare -SILENT -AUTO_SAVE OFF -C_EXPORT_FMT PLY -O " + ply;
  const std::string ransac = cc + " -RANSAC EPSILON_ABSOLUTE " + std::to_string(epsilon) + " BITMAP_EPSILON_ABSOLUTE " +
                             std::to_string(bitmapEpsilon) + " SUPPORT_POINTS " + std::to_string(cloud.pointCount() / 100) +
                             " MAX_NORMAL_DEV 25.84 PROBABILITY 0.05 ENABLE_PRIMITIVE PLANE OUTPUT_INDIVIDUAL_SUBCLOUDS"
                             " OUT_CLOUD_DIR " + (dir / "out").string() + " > " + (dir / "log.txt").string() + " 2>&1";
  double cpuBefore = cpuSeconds();
  auto t = Clock::now();
  (void)std::system((cc + " > /dev/null 2>&1").c_str());
  const double load = std::chrono::duration<double>(Clock::now() - t).count(), loadCpu = cpuSeconds() - cpuBefore;
  cpuBefore = cpuSeconds();
  t = Clock::now();
  (void)std::system(ransac.c_str());
  seconds = std::chrono::duration<double>(Clock::now() - t).count() - load;
  cpu = cpuSeconds() - cpuBefore - loadCpu;
  const spatial::KdTree tree(cloud);
  Planes p;
  for (const auto& entry : fs::directory_iterator(dir / "out")) {
    if (entry.path().extension() != ".ply") continue;
    auto sub = io::readPly(entry.path().string());
    if (!sub) continue;
    const core::PointCloud& c = sub.value().cloud;
    std::vector<std::uint32_t> ids;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < c.pointCount(); ++i) {
      const Eigen::Vector3d g = c.globalPosition(i);
      const Eigen::Vector3f local = (g - cloud.origin).cast<float>();
      const auto near = tree.knn(local, 1);
      if (near.empty() || near[0].squaredDistanceM2 > 1e-8f) continue;
      ids.push_back(near[0].id);
      mean += g;
    }
    if (ids.size() < 3) continue;
    mean /= static_cast<double>(ids.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < c.pointCount(); ++i) cov += (c.globalPosition(i) - mean) * (c.globalPosition(i) - mean).transpose();
    p.normals.push_back(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0));
    std::sort(ids.begin(), ids.end());
    p.inliers.push_back(std::move(ids));
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--rows") o.rows = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--cols") o.cols = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--scans") o.scans = std::stoi(value);
    else if (flag == "--peers") o.peers = value != "0";
    else if (flag == "--distance") o.distance = std::stod(value);
    else if (flag == "--region-growing") o.regionGrowing = value != "0";
    else if (flag == "--cloudcompare") o.cloudCompare = value != "0";
    else if (flag == "--runs") o.runs = std::max(1, std::stoi(value));
    else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  const simulation::Scene scene = simulation::makeFurnishedRoom(1);
  simulation::ScanSettings s;
  s.rows = o.rows;
  s.cols = o.cols;
  auto sim = simulation::simulateScans(scene, simulation::furnishedRoomScanners(o.scans, 1), s);
  const std::vector<std::uint32_t> instances = simulation::pointInstances(sim.value());
  core::Dataset& d = sim.value().dataset;
  (void)spatial::estimateNormals(d, spatial::NormalOptions{});
  std::printf("%zu points, %d scans of %u x %u; distance threshold %.3f m for every method; median of %d runs\n",
              d.cloud.pointCount(), o.scans, o.rows, o.cols, o.distance, o.runs);
  std::printf("CGAL %s, Open3D %s, PCL %s, CloudCompare (Debian's package, see dpkg -l cloudcompare)\n\n",
              CGAL_VERSION_STR, OPEN3D_VERSION, PCL_VERSION_PRETTY);
  std::printf("| method | seconds | CPU / wall | planes | surfaces recovered | worst precision | worst recall | worst normal (deg) | coverage |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  const double ownDefault = 0.01 * diagonal(d.cloud);
  const auto timed = [&](const std::function<Planes()>& method) {
    return medianRun(o.runs, [&](double&, double&) { return method(); });
  };
  report("pcan (CGAL + refinement)", timed([&] { return ours(d.cloud, true, o.distance); }), scene, instances);
  report("CGAL Efficient RANSAC as it is", timed([&] { return ours(d.cloud, false, o.distance); }), scene, instances);
  char label[160];
  std::snprintf(label, sizeof label, "pcan at its own default (epsilon %.3f m)", ownDefault);
  report(label, timed([&] { return ours(d.cloud, true, std::nullopt); }), scene, instances);
  std::snprintf(label, sizeof label, "CGAL as it is at its own default (epsilon %.3f m, the thesis's)", ownDefault);
  report(label, timed([&] { return ours(d.cloud, false, std::nullopt); }), scene, instances);
  if (o.regionGrowing) {  // minutes on a million points: only when asked
    report("pcan (CGAL region growing + refinement)",
           timed([&] { return ours(d.cloud, true, o.distance, segmentation::PlaneMethod::RegionGrowing); }), scene,
           instances);
  }
  if (!o.peers) return 0;
  const open3d::geometry::PointCloud open3dCloud = toOpen3d(d.cloud);
  report("Open3D SegmentPlane, repeated", timed([&] { return open3dRepeated(open3dCloud, o.distance); }), scene,
         instances);
  const auto pclCloud = bench::toPclCloud(d.cloud);
  report("PCL SACSegmentation, repeated", timed([&] { return pclRepeated(pclCloud, o.distance); }), scene, instances);
  if (o.cloudCompare) {
    writeForCloudCompare(d.cloud);
    report("CloudCompare RANSAC plugin (-RANSAC)",
           medianRun(o.runs, [&](double& wall, double& cpu) { return cloudCompare(d.cloud, o.distance, wall, cpu); }), scene, instances);
  }
  return 0;
}
