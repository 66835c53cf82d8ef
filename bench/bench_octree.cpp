// bench_octree: octree build, the Morton sort inside it, and queries of about 100 k points, on the
// seeded scene of octree_scene.h (docs/performance.md).
//
//   bench_octree [--benchmark_filter=...] [--benchmark_repetitions=5]
//
// Benchmarks:
//   build/1M, build/5M       Octree(cloud), default 64 points per leaf
//   .../morton_ordered       the same cloud with its points stored in Morton order (what reordering
//                            a cloud by mortonOrder gives): reading positions becomes sequential
//   sort/radix/5M            mortonOrder(cloud): bounds, codes and our radix sort (what the build uses)
//   sort/tbb_parallel_sort/5M  the same codes (bounds computed beforehand, untimed), sorted as
//                            (code, id) pairs by tbb::parallel_sort, then the ids copied out
//   query/SHAPE/5M           boxQuery, orientedBoxQuery, sphereQuery, frustumQuery into one reused
//                            vector; each shape is grown by bisection, untimed, to hold about 100 k
// Counters: points/s (input points for build and sort, returned points for queries), found.
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "octree_scene.h"
#include "spatial/kd_tree.h"
#include "spatial/octree.h"

namespace {

using pcan::core::PointCloud;
using pcan::spatial::Octree;

constexpr std::size_t kQueryTarget = 100'000;

enum class Layout { AsGenerated, MortonOrdered };

// The scene of pointCount points, made once per size and layout.
const PointCloud& scene(std::size_t pointCount, Layout layout = Layout::AsGenerated) {
  static std::map<std::pair<std::size_t, Layout>, PointCloud> clouds;
  const auto key = std::pair(pointCount, layout);
  if (auto it = clouds.find(key); it != clouds.end()) return it->second;
  PointCloud cloud = pcan::bench::makeOctreeScene(pointCount);
  if (layout == Layout::MortonOrdered) {
    const auto order = pcan::spatial::mortonOrder(cloud);
    PointCloud sorted;
    sorted.positions.resize(pointCount);
    for (std::size_t i = 0; i < pointCount; ++i) sorted.positions[i] = cloud.positions[order[i]];
    cloud = std::move(sorted);
  }
  return clouds.emplace(key, std::move(cloud)).first->second;
}

void setRate(benchmark::State& state, std::size_t points) {
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(points) * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate);
}

void BM_Build(benchmark::State& state, std::size_t pointCount, Layout layout) {
  const PointCloud& cloud = scene(pointCount, layout);
  for (auto _ : state) {
    Octree tree(cloud);
    benchmark::DoNotOptimize(tree.nodes().data());
  }
  setRate(state, pointCount);
  state.counters["nodes"] = static_cast<double>(Octree(cloud).nodes().size());
}

void BM_SortRadix(benchmark::State& state, std::size_t pointCount) {
  const PointCloud& cloud = scene(pointCount);
  for (auto _ : state) benchmark::DoNotOptimize(pcan::spatial::mortonOrder(cloud).data());
  setRate(state, pointCount);
}

struct Keyed {
  std::uint64_t code;
  std::uint32_t id;
  friend bool operator<(const Keyed& a, const Keyed& b) { return a.code < b.code || (a.code == b.code && a.id < b.id); }
};

void BM_SortTbb(benchmark::State& state, std::size_t pointCount) {
  const PointCloud& cloud = scene(pointCount);
  const auto [lo, hi] = cloud.localBounds();
  const float cellsPerMetre = static_cast<float>(1u << Octree::kMaxDepth) / (hi - lo).maxCoeff();
  const auto cell = [&](float offsetM) {
    return static_cast<std::uint32_t>(std::clamp(offsetM * cellsPerMetre, 0.0f, 2097151.0f));
  };
  for (auto _ : state) {
    pcan::core::Array<Keyed> keyed(pointCount);
    tbb::parallel_for(std::size_t{0}, pointCount, [&](std::size_t i) {
      const auto& p = cloud.positions[i];
      keyed[i] = {pcan::spatial::mortonEncode(cell(p.x - lo.x()), cell(p.y - lo.y()), cell(p.z - lo.z())),
                  static_cast<std::uint32_t>(i)};
    });
    tbb::parallel_sort(keyed.begin(), keyed.end());
    pcan::core::Array<std::uint32_t> order(pointCount);
    tbb::parallel_for(std::size_t{0}, pointCount, [&](std::size_t i) { order[i] = keyed[i].id; });
    benchmark::DoNotOptimize(order.data());
  }
  setRate(state, pointCount);
}

// The box of sceneBoxOfScale turned 0.6 rad about z, then tilted 0.3 rad about x.
pcan::spatial::OrientedBox orientedBoxOfScale(double s) {
  const Eigen::Matrix3f axes =
      (Eigen::AngleAxisf(0.6f, Eigen::Vector3f::UnitZ()) * Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitX()))
          .toRotationMatrix();
  return {{10, 6, 1}, axes, Eigen::Vector3f(10, 6, 2) * static_cast<float>(s)};
}

pcan::spatial::Sphere sphereOfScale(double s) {
  return {{10, 6, 0}, 12.0f * static_cast<float>(s)};
}

// A camera at (1, 1, 1.6) looking at (10, 6, 0.5) with a square field of view of s * 90 degrees.
pcan::spatial::Frustum frustumOfScale(double s) {
  const Eigen::Vector3f eye(1, 1, 1.6f), target(10, 6, 0.5f);
  const Eigen::Vector3f f = (target - eye).normalized(), r = f.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f up = r.cross(f);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.block<1, 3>(0, 0) = r.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view.block<3, 1>(0, 3) = Eigen::Vector3f(-r.dot(eye), -up.dot(eye), f.dot(eye));
  const float t = 1.0f / std::tan(static_cast<float>(s * std::numbers::pi / 4)), n = 0.1f, far = 50.0f;
  Eigen::Matrix4f proj = Eigen::Matrix4f::Zero();
  proj(0, 0) = t;
  proj(1, 1) = t;
  proj(2, 2) = -(far + n) / (far - n);
  proj(2, 3) = -2 * far * n / (far - n);
  proj(3, 2) = -1;
  return pcan::spatial::Frustum::fromViewProjection(proj * view);
}

template <class Shape>
void BM_Query(benchmark::State& state, Layout layout, Shape (*shapeOfScale)(double),
              void (Octree::*query)(const Shape&, std::vector<std::uint32_t>&) const) {
  const PointCloud& cloud = scene(5'000'000, layout);
  const Octree tree(cloud);
  std::vector<std::uint32_t> out;
  const Shape shape = shapeOfScale(pcan::bench::bisectScale(kQueryTarget, [&](double s) {
    (tree.*query)(shapeOfScale(s), out);
    return out.size();
  }));
  for (auto _ : state) {
    (tree.*query)(shape, out);
    benchmark::DoNotOptimize(out.data());
  }
  setRate(state, out.size());
  state.counters["found"] = static_cast<double>(out.size());
}

// kNN(16) at 100 k of the cloud's own points, taken in the cloud's order (consecutive queries near
// each other, as a growth asks them), from the octree (positions read in the cloud) or the k-d
// tree (its own copy in leaf order).
template <class Index>
void BM_Knn(benchmark::State& state, Layout layout) {
  const PointCloud& cloud = scene(5'000'000, layout);
  const Index index(cloud);
  constexpr std::size_t k = 16, queries = 100'000;
  const std::size_t step = cloud.pointCount() / queries;
  std::array<std::uint32_t, k> ids;
  std::array<float, k> d;
  std::size_t found = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < cloud.pointCount(); i += step) {
      const auto& p = cloud.positions[i];
      found += index.knn(Eigen::Vector3f(p.x, p.y, p.z), k, ids.data(), d.data());
    }
    benchmark::DoNotOptimize(found);
  }
  state.counters["queries/s"] =
      benchmark::Counter(static_cast<double>(queries) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pcan::spatial;
  std::vector<benchmark::internal::Benchmark*> slow, fast;
  slow.push_back(benchmark::RegisterBenchmark("build/1M", BM_Build, 1'000'000, Layout::AsGenerated));
  slow.push_back(benchmark::RegisterBenchmark("sort/radix/5M", BM_SortRadix, 5'000'000));
  slow.push_back(benchmark::RegisterBenchmark("sort/tbb_parallel_sort/5M", BM_SortTbb, 5'000'000));
  for (const auto& [suffix, layout] :
       {std::pair{"", Layout::AsGenerated}, {"/morton_ordered", Layout::MortonOrdered}}) {
    const auto name = [&](const std::string& stem) { return stem + "/5M" + suffix; };
    slow.push_back(benchmark::RegisterBenchmark(name("build").c_str(), BM_Build, 5'000'000, layout));
    fast.push_back(benchmark::RegisterBenchmark(name("query/box").c_str(), BM_Query<Aabb>, layout,
                                                pcan::bench::sceneBoxOfScale, &Octree::boxQuery));
    fast.push_back(benchmark::RegisterBenchmark(name("query/oriented_box").c_str(), BM_Query<OrientedBox>, layout,
                                                orientedBoxOfScale, &Octree::orientedBoxQuery));
    fast.push_back(benchmark::RegisterBenchmark(name("query/sphere").c_str(), BM_Query<Sphere>, layout, sphereOfScale,
                                                &Octree::sphereQuery));
    fast.push_back(benchmark::RegisterBenchmark(name("query/frustum").c_str(), BM_Query<Frustum>, layout,
                                                frustumOfScale, &Octree::frustumQuery));
    slow.push_back(benchmark::RegisterBenchmark(name("knn16/octree").c_str(), BM_Knn<Octree>, layout));
    slow.push_back(benchmark::RegisterBenchmark(name("knn16/kd_tree").c_str(), BM_Knn<pcan::spatial::KdTree>, layout));
  }
  for (auto* b : slow) b->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
  for (auto* b : fast) b->UseRealTime()->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
