// bench_normals_peers: normal estimation time (k nearest neighbours, PCA) of PointCloudAnnotator
// against Open3D, PCL and CGAL on the same float positions, in one program with one clock
// (docs/performance.md). Built only with -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_normals_peers [--runs N] [--only PEER] [--k 16] [--threads 2] [--leaf 16] [--viewpoint X,Y,Z]
//                       [--orient-propagate] [--tsv] [--write-normals DIR] FILE.ply...
//
// Peers (each on --threads threads, default 2):
//   pcan    pcan::spatial::KdTree build (leaf size --leaf, default 16) + pcan::spatial::estimateNormals
//           with default options but k and the viewpoint (oneTBB); parts: build, estimate. Whatever
//           those defaults do is timed (a density floor on the neighbourhood, propagation when no
//           viewpoint is given, where NormalOptions has them)
//   pcan-knn the same asking for plain k nearest neighbours, as the peers use, and no propagation
//           unless --orient-propagate: minimumRadius = 0, propagateOrientation = false where
//           NormalOptions has those fields (set through a requires-check, so this compiles with the
//           older NormalOptions of neighbourCount and viewpoint only, where both peers are the same)
//   open3d  open3d::geometry::PointCloud::EstimateNormals(KDTreeSearchParamKNN(k)) (OpenMP; builds its
//           own KDTreeFlann), then OrientNormalsTowardsCameraLocation when --viewpoint is given;
//           parts: estimate, orient
//   pcl     pcl::NormalEstimationOMP<PointXYZ, Normal>, setKSearch(k), pcl::search::KdTree (FLANN);
//           parts: build (the search tree's setInputCloud), estimate. PCL always flips normals toward
//           its viewpoint, (0,0,0) of the local frame unless --viewpoint is given
//   cgal    CGAL::pca_estimate_normals<Parallel_if_available_tag> (oneTBB; builds its own Kd_tree),
//           Epick kernel, then a flip toward --viewpoint (CGAL has no such function); parts:
//           estimate, orient
// With --orient-propagate, Open3D's OrientNormalsConsistentTangentPlane(k) and CGAL's
// mst_orient_normals(k) run after that and are timed on their own (the "propagate" columns; the
// main time excludes them); ours and PCL have no such step here.
//
// The file is loaded once with pcan::io::readPly; positions are float offsets from cloud.origin and
// every peer gets those same values, converted to its own point type (PointXYZ, Vector3d, Point_3)
// before the clock starts. --viewpoint is in the file's global frame (the origin is subtracted for
// the peers; ours takes it global). "first" is the first run of the process, "best" the fastest of
// N (default 3); the parts are those of the best run.
//
// --write-normals DIR writes each peer's final normals (of its last run) to DIR/<stem>.<peer>.normals:
// raw little-endian float32 nx ny nz per point, in the input file's point order (CGAL's
// mst_orient_normals reorders its range; each entry carries its input index back).
//
// --tsv prints one line per file and peer:
//   file peer points first_s best_s propagate_first_s propagate_best_s parts
// where the propagate columns are "-" when not run and parts is "name=seconds,...".
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>
#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/utility/Logging.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/common/atomic_file.h"
#include "io/ply/ply_reader.h"
#include "peers/pcl_cloud.h"
#include "spatial/kd_tree.h"
#include "spatial/normal_estimation.h"

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalEntry = std::tuple<CgalKernel::Point_3, CgalKernel::Vector_3, std::uint32_t>;  // point, normal, input index
static_assert(std::is_same_v<CGAL::Parallel_if_available_tag, CGAL::Parallel_tag>,
              "CGAL must see CGAL_LINKED_WITH_TBB, or pca_estimate_normals runs on one thread");
static_assert(std::endian::native == std::endian::little, "--write-normals writes the native float layout");

struct Settings {
  std::size_t k = 16;
  int threads = 2;
  int leafSize = 16;                         // ours only: the peers fix theirs (PCL, Open3D 15; CGAL 10)
  std::optional<Eigen::Vector3d> viewpoint;  // global frame
  bool propagate = false;
};

// One file, converted once to every peer's point type; peers reset what they change themselves.
struct Input {
  pcan::core::Dataset dataset;
  std::optional<Eigen::Vector3d> localViewpoint;
  std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> pclCloud;
  std::shared_ptr<open3d::geometry::PointCloud> o3dCloud;
  std::vector<CgalEntry> cgalPoints;
};

struct Timing {
  double seconds = 0;
  std::optional<double> propagateSeconds;
  std::vector<std::pair<std::string, double>> parts;
};

// A peer's run: the normals go into `normals` (3 floats a point, input order) when it is not null,
// after the clock has stopped.
struct Peer {
  std::string name;
  std::function<void(Input&)> prepare;
  std::function<std::optional<Timing>(Input&, const Settings&, std::vector<float>* normals)> run;
};

// Plain k nearest neighbours and propagation only when asked, for NormalOptions that can do more.
template <typename Options>
void askPlainKNearest(Options& o, bool propagate) {
  if constexpr (requires { o.minimumRadius = 0.0; }) o.minimumRadius = 0.0;
  if constexpr (requires { o.propagateOrientation = propagate; }) o.propagateOrientation = propagate;
}

std::optional<Timing> runPcan(Input& in, const Settings& s, bool plainKNearest, std::vector<float>* normals) {
  pcan::spatial::NormalOptions options;
  options.neighbourCount = static_cast<int>(s.k);
  options.viewpoint = s.viewpoint;
  if (plainKNearest) askPlainKNearest(options, s.propagate);
  auto start = Clock::now();
  const pcan::spatial::KdTree tree(in.dataset.cloud, s.leafSize);
  const double build = secondsSince(start);
  start = Clock::now();
  if (auto status = pcan::spatial::estimateNormals(in.dataset, tree, options); !status) {
    std::cerr << "bench_normals_peers: " << status.error().describe() << "\n";
    return std::nullopt;
  }
  const double estimate = secondsSince(start);
  if (normals) {
    const auto& n = in.dataset.cloud.normals;
    normals->resize(3 * n.size());
    for (std::size_t i = 0; i < n.size(); ++i) {
      (*normals)[3 * i] = n[i].x;
      (*normals)[3 * i + 1] = n[i].y;
      (*normals)[3 * i + 2] = n[i].z;
    }
  }
  return Timing{build + estimate, std::nullopt, {{"build", build}, {"estimate", estimate}}};
}

std::vector<Peer> peers() {
  return {
      {"pcan", [](Input&) {},
       [](Input& in, const Settings& s, std::vector<float>* normals) { return runPcan(in, s, false, normals); }},
      {"pcan-knn", [](Input&) {},
       [](Input& in, const Settings& s, std::vector<float>* normals) { return runPcan(in, s, true, normals); }},
      {"open3d",
       [](Input& in) {
         const auto& cloud = in.dataset.cloud;
         in.o3dCloud = std::make_shared<open3d::geometry::PointCloud>();
         in.o3dCloud->points_.resize(cloud.pointCount());
         for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
           const auto& p = cloud.positions[i];
           in.o3dCloud->points_[i] = Eigen::Vector3d(p.x, p.y, p.z);
         }
       },
       [](Input& in, const Settings& s, std::vector<float>* normals) -> std::optional<Timing> {
         open3d::geometry::PointCloud& pc = *in.o3dCloud;
         // With normals present, EstimateNormals flips the new ones toward the old: start bare.
         pc.normals_.clear();
         pc.covariances_.clear();
         auto start = Clock::now();
         pc.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(static_cast<int>(s.k)));
         const double estimate = secondsSince(start);
         start = Clock::now();
         if (in.localViewpoint) pc.OrientNormalsTowardsCameraLocation(*in.localViewpoint);
         const double orient = secondsSince(start);
         Timing t{estimate + orient, std::nullopt, {{"estimate", estimate}, {"orient", orient}}};
         if (s.propagate) {
           start = Clock::now();
           pc.OrientNormalsConsistentTangentPlane(s.k);
           t.propagateSeconds = secondsSince(start);
         }
         if (!pc.HasNormals()) return std::nullopt;
         if (normals) {
           normals->resize(3 * pc.normals_.size());
           for (std::size_t i = 0; i < pc.normals_.size(); ++i) {
             for (int c = 0; c < 3; ++c)
               (*normals)[3 * i + static_cast<std::size_t>(c)] = static_cast<float>(pc.normals_[i][c]);
           }
         }
         return t;
       }},
      {"pcl",
       [](Input& in) {
         const auto& cloud = in.dataset.cloud;
         in.pclCloud = pcan::bench::toPclCloud(cloud);
       },
       [](Input& in, const Settings& s, std::vector<float>* normals) -> std::optional<Timing> {
         auto start = Clock::now();
         // Built here so that it can be timed apart: compute() keeps a tree already over its input.
         auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
         tree->setInputCloud(in.pclCloud);
         const double build = secondsSince(start);
         start = Clock::now();
         pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(s.threads));
         ne.setInputCloud(in.pclCloud);
         ne.setSearchMethod(tree);
         ne.setKSearch(static_cast<int>(s.k));
         if (in.localViewpoint) {
           const Eigen::Vector3f v = in.localViewpoint->cast<float>();
           ne.setViewPoint(v.x(), v.y(), v.z());
         }
         pcl::PointCloud<pcl::Normal> out;
         ne.compute(out);
         const double estimate = secondsSince(start);
         if (out.size() != in.pclCloud->size()) return std::nullopt;
         if (normals) {
           normals->resize(3 * out.size());
           for (std::size_t i = 0; i < out.size(); ++i) {
             (*normals)[3 * i] = out[i].normal_x;
             (*normals)[3 * i + 1] = out[i].normal_y;
             (*normals)[3 * i + 2] = out[i].normal_z;
           }
         }
         return Timing{build + estimate, std::nullopt, {{"build", build}, {"estimate", estimate}}};
       }},
      {"cgal", [](Input&) {},
       [](Input& in, const Settings& s, std::vector<float>* normals) -> std::optional<Timing> {
         const auto& cloud = in.dataset.cloud;
         in.cgalPoints.resize(cloud.pointCount());
         for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
           const auto& p = cloud.positions[i];
           in.cgalPoints[i] = {CgalKernel::Point_3(p.x, p.y, p.z), CGAL::NULL_VECTOR, static_cast<std::uint32_t>(i)};
         }
         const auto params = CGAL::parameters::point_map(CGAL::Nth_of_tuple_property_map<0, CgalEntry>())
                                 .normal_map(CGAL::Nth_of_tuple_property_map<1, CgalEntry>());
         auto start = Clock::now();
         CGAL::pca_estimate_normals<CGAL::Parallel_if_available_tag>(in.cgalPoints, static_cast<unsigned>(s.k), params);
         const double estimate = secondsSince(start);
         start = Clock::now();
         if (in.localViewpoint) {
           const CgalKernel::Point_3 view((*in.localViewpoint)[0], (*in.localViewpoint)[1], (*in.localViewpoint)[2]);
           tbb::parallel_for(std::size_t{0}, in.cgalPoints.size(), [&](std::size_t i) {
             auto& [p, n, id] = in.cgalPoints[i];
             if (n * (view - p) < 0) n = -n;
           });
         }
         const double orient = secondsSince(start);
         Timing t{estimate + orient, std::nullopt, {{"estimate", estimate}, {"orient", orient}}};
         if (s.propagate) {
           start = Clock::now();
           const auto unoriented = CGAL::mst_orient_normals(in.cgalPoints, static_cast<unsigned>(s.k), params);
           t.propagateSeconds = secondsSince(start);
           const auto left = in.cgalPoints.end() - unoriented;
           if (left > 0)
             std::cerr << "bench_normals_peers: cgal: mst_orient_normals left " << left << " normals unoriented\n";
         }
         if (normals) {
           normals->resize(3 * in.cgalPoints.size());
           for (const auto& [p, n, id] : in.cgalPoints) {
             (*normals)[3 * std::size_t{id}] = static_cast<float>(n.x());
             (*normals)[3 * std::size_t{id} + 1] = static_cast<float>(n.y());
             (*normals)[3 * std::size_t{id} + 2] = static_cast<float>(n.z());
           }
         }
         return t;
       }},
  };
}

pcan::core::Status writeNormals(const std::string& path, const std::vector<float>& normals) {
  auto writer = pcan::io::AtomicFileWriter::create(path);
  if (!writer) return writer.error();
  if (auto s = writer.value().write(normals.data(), normals.size() * sizeof(float)); !s) return s;
  return writer.value().commit();
}

std::optional<Eigen::Vector3d> parseViewpoint(const std::string& text) {
  std::istringstream in(text);
  Eigen::Vector3d v;
  char comma1 = 0, comma2 = 0;
  if (!(in >> v[0] >> comma1 >> v[1] >> comma2 >> v[2]) || comma1 != ',' || comma2 != ',' || !in.eof() ||
      !v.allFinite()) {
    return std::nullopt;
  }
  return v;
}

struct Row {
  std::string file, peer;
  std::size_t points = 0;
  double first = 0, best = 0;
  std::optional<double> propagateFirst, propagateBest;
  std::vector<std::pair<std::string, double>> parts;
};

void usage() {
  std::cerr << "usage: bench_normals_peers [--runs N] [--only pcan|pcan-knn|open3d|pcl|cgal] [--k 16] [--threads 2] "
               "[--leaf 16]\n"
               "                           [--viewpoint X,Y,Z] [--orient-propagate] [--tsv] [--write-normals DIR] "
               "FILE.ply...\n";
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  Settings settings;
  std::string only, normalsDir;
  bool tsv = false;
  std::vector<std::string> files;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const bool hasValue = i + 1 < argc;
      if (arg == "--runs" && hasValue) {
        runs = std::max(1, std::stoi(argv[++i]));
      } else if (arg == "--only" && hasValue) {
        only = argv[++i];
      } else if (arg == "--k" && hasValue) {
        settings.k = std::stoul(argv[++i]);
      } else if (arg == "--threads" && hasValue) {
        settings.threads = std::max(1, std::stoi(argv[++i]));
      } else if (arg == "--leaf" && hasValue) {
        settings.leafSize = std::max(1, std::stoi(argv[++i]));
      } else if (arg == "--viewpoint" && hasValue) {
        settings.viewpoint = parseViewpoint(argv[++i]);
        if (!settings.viewpoint) {
          std::cerr << "bench_normals_peers: --viewpoint expects X,Y,Z, found '" << argv[i] << "'\n";
          return 2;
        }
      } else if (arg == "--orient-propagate") {
        settings.propagate = true;
      } else if (arg == "--write-normals" && hasValue) {
        normalsDir = argv[++i];
      } else if (arg == "--tsv") {
        tsv = true;
      } else if (arg == "-h" || arg == "--help") {
        usage();
        return 0;
      } else if (!arg.empty() && arg[0] == '-') {
        usage();
        return 2;
      } else {
        files.push_back(arg);
      }
    }
  } catch (const std::exception&) {
    usage();
    return 2;
  }
  const auto all = peers();
  if (!only.empty() && std::none_of(all.begin(), all.end(), [&](const Peer& p) { return p.name == only; })) {
    std::cerr << "bench_normals_peers: unknown peer '" << only << "' (pcan, pcan-knn, open3d, pcl, cgal)\n";
    return 2;
  }
  if (files.empty() || settings.k < 3) {
    usage();
    return 2;
  }
  if (!normalsDir.empty()) std::filesystem::create_directories(normalsDir);
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                  static_cast<std::size_t>(settings.threads));
  omp_set_num_threads(settings.threads);
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);

  std::vector<Row> rows;
  for (const auto& file : files) {
    auto loaded = pcan::io::readPly(file);
    if (!loaded) {
      std::cerr << "bench_normals_peers: " << loaded.error().describe() << "\n";
      return 1;
    }
    Input in{std::move(loaded.value()), std::nullopt, nullptr, nullptr, {}};
    if (settings.viewpoint) in.localViewpoint = *settings.viewpoint - in.dataset.cloud.origin;
    const std::string stem = std::filesystem::path(file).stem().string();
    for (const auto& peer : all) {
      if (!only.empty() && peer.name != only) continue;
      peer.prepare(in);
      Row row;
      row.file = file;
      row.peer = peer.name;
      row.points = in.dataset.cloud.pointCount();
      std::vector<float> normals;
      bool failed = false;
      for (int r = 0; r < runs && !failed; ++r) {
        const bool last = r + 1 == runs;
        const auto t = peer.run(in, settings, last && !normalsDir.empty() ? &normals : nullptr);
        if (!t) {
          failed = true;
          break;
        }
        if (r == 0) {
          row.first = t->seconds;
          row.propagateFirst = t->propagateSeconds;
        }
        if (r == 0 || t->seconds < row.best) {
          row.best = t->seconds;
          row.parts = t->parts;
        }
        if (t->propagateSeconds && (!row.propagateBest || *t->propagateSeconds < *row.propagateBest)) {
          row.propagateBest = t->propagateSeconds;
        }
      }
      if (failed) {
        std::cerr << "bench_normals_peers: " << peer.name << " failed on " << file << "\n";
        continue;
      }
      if (!normalsDir.empty()) {
        const std::string path = normalsDir + "/" + stem + "." + peer.name + ".normals";
        if (auto s = writeNormals(path, normals); !s) {
          std::cerr << "bench_normals_peers: " << s.error().describe() << "\n";
          return 1;
        }
      }
      rows.push_back(row);
    }
  }

  auto partsText = [](const Row& r) {
    std::string s;
    char buf[64];
    for (const auto& [name, seconds] : r.parts) {
      std::snprintf(buf, sizeof buf, "%s%s=%.6f", s.empty() ? "" : ",", name.c_str(), seconds);
      s += buf;
    }
    return s;
  };
  auto optional = [](const std::optional<double>& v, const char* format) {
    char buf[32];
    if (!v) return std::string("-");
    std::snprintf(buf, sizeof buf, format, *v);
    return std::string(buf);
  };
  if (tsv) {
    for (const auto& r : rows) {
      std::printf("%s\t%s\t%zu\t%.6f\t%.6f\t%s\t%s\t%s\n", r.file.c_str(), r.peer.c_str(), r.points, r.first, r.best,
                  optional(r.propagateFirst, "%.6f").c_str(), optional(r.propagateBest, "%.6f").c_str(),
                  partsText(r).c_str());
    }
    return 0;
  }
  std::printf("k = %zu, %d threads, best of %d runs; seconds\n\n", settings.k, settings.threads, runs);
  std::printf(
      "| file | peer | points | first | best | Mpoints/s | parts of the best run | propagate first | propagate best |\n"
      "|---|---|---:|---:|---:|---:|---|---:|---:|\n");
  for (const auto& r : rows) {
    std::printf("| %s | %s | %zu | %.4f | %.4f | %.2f | %s | %s | %s |\n", r.file.c_str(), r.peer.c_str(), r.points,
                r.first, r.best, static_cast<double>(r.points) / r.best / 1e6, partsText(r).c_str(),
                optional(r.propagateFirst, "%.4f").c_str(), optional(r.propagateBest, "%.4f").c_str());
  }
  return 0;
}
