// bench_kdtree_peers: k-d tree build and kNN query time of PointCloudAnnotator's KdTree against raw
// nanoflann, PCL and Open3D on the same float positions, in one program with one clock
// (docs/performance.md). Built only with -DPCAN_BUILD_PEER_BENCH=ON.
//
//   bench_kdtree_peers [--runs N] [--only TREE] [--k 16] [--queries 100000] [--leaf 16]
//                      [--threads 2] [--check 1000] [--tsv] FILE.ply...
//
// Trees:
//   pcan       pcan::spatial::KdTree over the cloud's positions in place, leaf size --leaf
//   nanoflann  nanoflann 1.4.3 KDTreeSingleIndexAdaptor<L2_Simple_Adaptor<float>, 3> over the same
//              positions through the plainest adaptor (p[dim]), leaf size --leaf
//   pcl        pcl::KdTreeFLANN<pcl::PointXYZ> (FLANN KDTreeSingleIndex, leaf 15 fixed by PCL)
//   open3d     open3d::geometry::KDTreeFlann (nanoflann over a copy in double, run-time dimension,
//              leaf 15 fixed by Open3D)
//
// Every run builds the tree, then answers the same --queries kNN(k) queries once on one thread and
// once with tbb::parallel_for over --threads threads (both trees promise concurrent const
// queries). The query points are a fixed-seed random sample of the cloud's own points, each moved
// by up to 1 cm along each axis, in random order (no locality to help the caches). "build" and
// "query" are the best of N runs, "first" the first build of the process. Peers get the
// positions converted to their own types (PointXYZ, Vector3d) before the clock starts.
//
// Correctness: the first --check queries are answered again (untimed) and compared with a brute
// force scan in double precision: a "mismatch" is a query whose sorted squared distances differ
// from the true ones by more than 1e-6 relative; a "tie" is one with the right distances but
// another point at an equal k-th distance. The parallel run's id checksum must equal the
// single-threaded one ("parallel ok"). --tsv prints one line per file and tree:
// file tree points leaf build_first build query1 query2 total1 total2 mismatches ties checked parallel_ok
// (seconds; total1 = best build + query on one thread in one run, total2 the same with threads).
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/utility/Logging.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <nanoflann.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/ply/ply_reader.h"
#include "peers/pcl_cloud.h"
#include "spatial/kd_tree.h"

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr std::uint64_t kSeed = 0x6b64'7472'6565'0016ULL;
constexpr float kQueryOffsetM = 0.01f;

std::uint64_t splitmix(std::uint64_t& state) {
  std::uint64_t x = (state += 0x9e3779b97f4a7c15ULL);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The query points: the same on every machine (splitmix64, no std:: distribution).
std::vector<pcan::core::Vec3f> makeQueries(const pcan::core::PointCloud& cloud, std::size_t count) {
  std::uint64_t state = kSeed;
  auto unit = [&] { return static_cast<float>(static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53); };
  std::vector<pcan::core::Vec3f> q(count);
  for (auto& p : q) {
    const pcan::core::Vec3f& base = cloud.positions[splitmix(state) % cloud.pointCount()];
    p = {base.x + kQueryOffsetM * (2 * unit() - 1), base.y + kQueryOffsetM * (2 * unit() - 1),
         base.z + kQueryOffsetM * (2 * unit() - 1)};
  }
  return q;
}

// One query's answer as the comparison wants it: ids and squared distances, any order.
struct Answer {
  std::vector<std::uint32_t> ids;
  std::vector<double> squaredDistances;
};

// A built tree: answers one query into `ids`/`d2` (k entries each), returns how many it found.
// Must be callable from several threads at once (each with its own buffers).
struct Tree {
  std::function<std::size_t(const pcan::core::Vec3f& q, std::uint32_t* ids, double* d2)> query;
  std::shared_ptr<void> keep;
};

struct Input {
  const pcan::core::PointCloud* cloud;
  std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> pclCloud;  // made lazily, untimed
  std::shared_ptr<open3d::geometry::PointCloud> o3dCloud;
};

struct Contender {
  std::string name;
  std::function<void(Input&)> prepare;  // untimed conversion to the peer's point type
  std::function<Tree(Input&, std::size_t k, int leafSize)> build;
  std::function<int(int leafSize)> leafOf;
};

// ---- raw nanoflann: the adaptor a nanoflann user writes first -----------------------------------

struct RawAdaptor {
  const float* xyz;  // pointCount x 3, row-major
  std::size_t count;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return count; }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const { return xyz[3 * i + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using RawIndex =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, RawAdaptor>, RawAdaptor, 3, std::uint32_t>;

std::vector<Contender> contenders() {
  return {
      {"pcan", [](Input&) {},
       [](Input& in, std::size_t k, int leafSize) {
         auto tree = std::make_shared<pcan::spatial::KdTree>(*in.cloud, leafSize);
         return Tree{[tree = tree.get(), k](const pcan::core::Vec3f& q, std::uint32_t* ids, double* d2) {
                       float d[64];
                       const std::size_t n = tree->knn(Eigen::Vector3f(q.x, q.y, q.z), k, ids, d);
                       for (std::size_t i = 0; i < n; ++i) d2[i] = d[i];
                       return n;
                     },
                     tree};
       },
       [](int leafSize) { return leafSize; }},
      {"nanoflann", [](Input&) {},
       [](Input& in, std::size_t k, int leafSize) {
         struct Holder {
           RawAdaptor adaptor;
           RawIndex index;
           Holder(const pcan::core::PointCloud& c, int leaf)
               : adaptor{reinterpret_cast<const float*>(c.positions.data()), c.pointCount()},
                 index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(leaf))) {
             index.buildIndex();
           }
         };
         static_assert(sizeof(pcan::core::Vec3f) == 3 * sizeof(float));
         auto h = std::make_shared<Holder>(*in.cloud, leafSize);
         return Tree{[index = &h->index, k](const pcan::core::Vec3f& q, std::uint32_t* ids, double* d2) {
                       float d[64];
                       const float p[3] = {q.x, q.y, q.z};
                       const std::size_t n = index->knnSearch(p, k, ids, d);
                       for (std::size_t i = 0; i < n; ++i) d2[i] = d[i];
                       return n;
                     },
                     h};
       },
       [](int leafSize) { return leafSize; }},
      {"pcl",
       [](Input& in) {
         auto c = pcan::bench::toPclCloud(*in.cloud);
         in.pclCloud = c;
       },
       [](Input& in, std::size_t k, int) {
         auto tree = std::make_shared<pcl::KdTreeFLANN<pcl::PointXYZ>>();
         tree->setInputCloud(in.pclCloud);
         return Tree{[tree = tree.get(), k](const pcan::core::Vec3f& q, std::uint32_t* ids, double* d2) {
                       // PCL's API fills vectors; a thread keeps its own across queries.
                       thread_local pcl::Indices found;
                       thread_local std::vector<float> d;
                       const int n =
                           tree->nearestKSearch(pcl::PointXYZ(q.x, q.y, q.z), static_cast<unsigned>(k), found, d);
                       for (int i = 0; i < n; ++i) {
                         ids[i] = static_cast<std::uint32_t>(found[static_cast<std::size_t>(i)]);
                         d2[i] = d[static_cast<std::size_t>(i)];
                       }
                       return static_cast<std::size_t>(std::max(n, 0));
                     },
                     tree};
       },
       [](int) { return 15; }},
      {"open3d",
       [](Input& in) {
         auto c = std::make_shared<open3d::geometry::PointCloud>();
         c->points_.resize(in.cloud->pointCount());
         for (std::size_t i = 0; i < in.cloud->pointCount(); ++i) {
           const auto& p = in.cloud->positions[i];
           c->points_[i] = Eigen::Vector3d(p.x, p.y, p.z);
         }
         in.o3dCloud = c;
       },
       [](Input& in, std::size_t k, int) {
         auto tree = std::make_shared<open3d::geometry::KDTreeFlann>(*in.o3dCloud);
         return Tree{[tree = tree.get(), k](const pcan::core::Vec3f& q, std::uint32_t* ids, double* d2) {
                       thread_local std::vector<int> found;
                       thread_local std::vector<double> d;
                       const int n = tree->SearchKNN(Eigen::Vector3d(q.x, q.y, q.z), static_cast<int>(k), found, d);
                       for (int i = 0; i < n; ++i) {
                         ids[i] = static_cast<std::uint32_t>(found[static_cast<std::size_t>(i)]);
                         d2[i] = d[static_cast<std::size_t>(i)];
                       }
                       return static_cast<std::size_t>(std::max(n, 0));
                     },
                     tree};
       },
       [](int) { return 15; }},
  };
}

// ---- timing -------------------------------------------------------------------------------------

// The sum of every returned id: the same however the queries are spread over threads.
std::uint64_t querySerial(const Tree& tree, const std::vector<pcan::core::Vec3f>& queries, std::size_t k) {
  std::vector<std::uint32_t> ids(k);
  std::vector<double> d2(k);
  std::uint64_t sum = 0;
  for (const auto& q : queries) {
    const std::size_t n = tree.query(q, ids.data(), d2.data());
    for (std::size_t i = 0; i < n; ++i) sum += ids[i];
  }
  return sum;
}

std::uint64_t queryParallel(const Tree& tree, const std::vector<pcan::core::Vec3f>& queries, std::size_t k) {
  std::atomic<std::uint64_t> total{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 1024),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::vector<std::uint32_t> ids(k);
                      std::vector<double> d2(k);
                      std::uint64_t sum = 0;
                      for (std::size_t j = r.begin(); j != r.end(); ++j) {
                        const std::size_t n = tree.query(queries[j], ids.data(), d2.data());
                        for (std::size_t i = 0; i < n; ++i) sum += ids[i];
                      }
                      total += sum;
                    });
  return total.load();
}

// ---- correctness --------------------------------------------------------------------------------

// The k nearest points by scanning all of them, in double (exact for float inputs' differences).
std::vector<Answer> bruteForce(const pcan::core::PointCloud& cloud, const std::vector<pcan::core::Vec3f>& queries,
                               std::size_t count, std::size_t k) {
  std::vector<Answer> out(count);
  tbb::parallel_for(std::size_t{0}, count, [&](std::size_t j) {
    const auto& q = queries[j];
    std::vector<std::pair<double, std::uint32_t>> heap;  // max-heap on distance, k entries
    heap.reserve(k + 1);
    for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
      const auto& p = cloud.positions[i];
      const double dx = double{p.x} - q.x, dy = double{p.y} - q.y, dz = double{p.z} - q.z;
      const double d = dx * dx + dy * dy + dz * dz;
      if (heap.size() < k) {
        heap.emplace_back(d, static_cast<std::uint32_t>(i));
        std::push_heap(heap.begin(), heap.end());
      } else if (d < heap.front().first) {
        std::pop_heap(heap.begin(), heap.end());
        heap.back() = {d, static_cast<std::uint32_t>(i)};
        std::push_heap(heap.begin(), heap.end());
      }
    }
    for (const auto& [d, id] : heap) {
      out[j].ids.push_back(id);
      out[j].squaredDistances.push_back(d);
    }
  });
  return out;
}

struct Check {
  std::size_t mismatches = 0, ties = 0, checked = 0;
};

Check compare(const Tree& tree, const std::vector<pcan::core::Vec3f>& queries, const std::vector<Answer>& truth,
              std::size_t k) {
  Check c;
  std::vector<std::uint32_t> ids(k);
  std::vector<double> d2(k);
  for (std::size_t j = 0; j < truth.size(); ++j) {
    const std::size_t n = tree.query(queries[j], ids.data(), d2.data());
    std::vector<double> got(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(n));
    std::vector<double> want = truth[j].squaredDistances;
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    bool same = got.size() == want.size();
    for (std::size_t i = 0; same && i < got.size(); ++i) same = std::abs(got[i] - want[i]) <= 1e-6 * want[i] + 1e-12;
    std::vector<std::uint32_t> a(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(n)), b = truth[j].ids;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ++c.checked;
    if (!same) {
      ++c.mismatches;
    } else if (a != b) {
      ++c.ties;
    }
  }
  return c;
}

// ---- output -------------------------------------------------------------------------------------

struct Row {
  std::string file, tree;
  std::size_t points = 0;
  int leaf = 0;
  double buildFirst = 0, build = 0, query1 = 0, query2 = 0, total1 = 0, total2 = 0;
  Check check;
  bool parallelOk = true;
};

void usage() {
  std::cerr << "usage: bench_kdtree_peers [--runs N] [--only pcan|nanoflann|pcl|open3d] [--k 16] [--queries 100000]\n"
               "                          [--leaf 16] [--threads 2] [--check 1000] [--tsv] FILE.ply...\n";
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3, leafSize = 16, threads = 2;
  std::size_t k = 16, queryCount = 100000, checkCount = 1000;
  std::string only;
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
        k = std::stoul(argv[++i]);
      } else if (arg == "--queries" && hasValue) {
        queryCount = std::stoul(argv[++i]);
      } else if (arg == "--leaf" && hasValue) {
        leafSize = std::stoi(argv[++i]);
      } else if (arg == "--threads" && hasValue) {
        threads = std::max(1, std::stoi(argv[++i]));
      } else if (arg == "--check" && hasValue) {
        checkCount = std::stoul(argv[++i]);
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
  const auto all = contenders();
  if (!only.empty() && std::none_of(all.begin(), all.end(), [&](const Contender& c) { return c.name == only; })) {
    std::cerr << "bench_kdtree_peers: unknown tree '" << only << "' (pcan, nanoflann, pcl, open3d)\n";
    return 2;
  }
  if (files.empty() || k < 1 || k > 64 || leafSize < 1) {
    usage();
    return 2;
  }
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);

  std::vector<Row> rows;
  for (const auto& file : files) {
    auto loaded = pcan::io::readPly(file);
    if (!loaded) {
      std::cerr << "bench_kdtree_peers: " << loaded.error().describe() << "\n";
      return 1;
    }
    const pcan::core::PointCloud& cloud = loaded.value().cloud;
    if (cloud.pointCount() < k) {
      std::cerr << "bench_kdtree_peers: " << file << " has fewer than " << k << " points\n";
      return 1;
    }
    const auto queries = makeQueries(cloud, queryCount);
    const std::vector<Answer> truth = bruteForce(cloud, queries, std::min(checkCount, queryCount), k);
    Input in{&cloud, nullptr, nullptr};
    for (const auto& c : all) {
      if (!only.empty() && c.name != only) continue;
      c.prepare(in);
      Row row;
      row.file = file;
      row.tree = c.name;
      row.points = cloud.pointCount();
      row.leaf = c.leafOf(leafSize);
      for (int r = 0; r < runs; ++r) {
        auto start = Clock::now();
        Tree tree = c.build(in, k, leafSize);
        const double build = secondsSince(start);
        start = Clock::now();
        const std::uint64_t serialSum = querySerial(tree, queries, k);
        const double q1 = secondsSince(start);
        start = Clock::now();
        const std::uint64_t parallelSum = queryParallel(tree, queries, k);
        const double q2 = secondsSince(start);
        row.parallelOk = row.parallelOk && serialSum == parallelSum;
        if (r == 0) {
          row.buildFirst = row.build = build;
          row.query1 = q1;
          row.query2 = q2;
          row.total1 = build + q1;
          row.total2 = build + q2;
          row.check = compare(tree, queries, truth, k);
        }
        row.build = std::min(row.build, build);
        row.query1 = std::min(row.query1, q1);
        row.query2 = std::min(row.query2, q2);
        row.total1 = std::min(row.total1, build + q1);
        row.total2 = std::min(row.total2, build + q2);
      }
      rows.push_back(row);
    }
    in.pclCloud.reset();
    in.o3dCloud.reset();
  }

  if (tsv) {
    for (const auto& r : rows) {
      std::printf("%s\t%s\t%zu\t%d\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\t%.6f\t%zu\t%zu\t%zu\t%d\n", r.file.c_str(),
                  r.tree.c_str(), r.points, r.leaf, r.buildFirst, r.build, r.query1, r.query2, r.total1, r.total2,
                  r.check.mismatches, r.check.ties, r.check.checked, r.parallelOk ? 1 : 0);
    }
    return 0;
  }
  std::printf("%zu kNN(%zu) queries, best of %d runs, %d threads for the parallel column; seconds\n\n", queryCount, k,
              runs, threads);
  std::printf(
      "| file | tree | points | leaf | build first | build | query 1 thread | query %d threads | build + query 1 | "
      "build + query %d | mismatches | ties | parallel ok "
      "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
      threads, threads);
  for (const auto& r : rows) {
    std::printf("| %s | %s | %zu | %d | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | %zu / %zu | %zu | %s |\n",
                r.file.c_str(), r.tree.c_str(), r.points, r.leaf, r.buildFirst, r.build, r.query1, r.query2, r.total1,
                r.total2, r.check.mismatches, r.check.checked, r.check.ties, r.parallelOk ? "yes" : "NO");
  }
  return 0;
}
