#include "document/index_cache.h"

#include <chrono>
#include <new>

#include "core/point_flags.h"
#include "spatial/normal_estimation.h"

namespace pcan::document {

namespace {

// An index that keeps the dataset it points into alive as long as itself.
template <typename T>
std::shared_ptr<const T> holding(std::shared_ptr<const core::Dataset> dataset, T* index) {
  return std::shared_ptr<const T>(index, [keep = std::move(dataset)](const T* p) { delete p; });
}

}  // namespace

IndexCache::IndexCache(std::shared_ptr<const core::Dataset> dataset) : m_dataset(std::move(dataset)) {}

IndexCache::~IndexCache() {
  m_closing = true;
  for (std::future<void>& w : m_workers) w.wait();
}

template <typename T>
core::Result<std::shared_ptr<const T>> IndexCache::get(
    Slot<T>& slot, IndexKind kind, const std::function<core::Result<std::shared_ptr<const T>>()>& build) {
  std::promise<core::Result<std::shared_ptr<const T>>> promise;
  std::shared_future<core::Result<std::shared_ptr<const T>>> pending;
  bool mine = false;
  {
    const std::lock_guard lock(m_mutex);
    if (!slot.result.valid()) {
      slot.result = promise.get_future().share();
      mine = true;
    }
    pending = slot.result;
  }
  if (!mine) return pending.get();  // built, or being built by another thread: wait for it
  core::Result<std::shared_ptr<const T>> built = core::makeError(core::ErrorCode::IoFailure, "not built");
  try {
    built = build();
  } catch (const std::bad_alloc&) {
    built = core::makeError(core::ErrorCode::IoFailure, "out of memory building an index of " +
                                                            std::to_string(m_dataset->cloud.pointCount()) + " points");
  }
  {
    const std::lock_guard lock(m_mutex);
    if (built) {
      ++m_builds[kind];
    } else {
      slot.result = {};  // not kept: the next query tries again
    }
  }
  promise.set_value(built);
  return built;
}

std::shared_ptr<const spatial::Octree> IndexCache::octree() {
  auto r = get<spatial::Octree>(m_octree, IndexKind::Octree, [&]() -> core::Result<std::shared_ptr<const spatial::Octree>> {
    return holding(m_dataset, new spatial::Octree(m_dataset->cloud));
  });
  return r ? r.value() : nullptr;
}

core::Result<std::shared_ptr<const spatial::KdTree>> IndexCache::kdTreeOrError() {
  return get<spatial::KdTree>(m_kdTree, IndexKind::KdTree, [&]() -> core::Result<std::shared_ptr<const spatial::KdTree>> {
    return holding(m_dataset, new spatial::KdTree(m_dataset->cloud));
  });
}

core::Result<std::span<const float>> IndexCache::curvature() {
  const core::PointCloud& cloud = m_dataset->cloud;
  if (!cloud.hasNormals()) return core::makeError(core::ErrorCode::InvalidArgument, "the cloud has no normals");
  if (cloud.curvature.size() == cloud.pointCount()) return std::span<const float>(cloud.curvature.data(), cloud.pointCount());
  const auto tree = octree();
  auto estimated = get<core::Array<float>>(m_curvature, IndexKind::Curvature,
                                           [&]() -> core::Result<std::shared_ptr<const core::Array<float>>> {
    // Over the octree, in place: no k-d tree's copy of the positions, no cloud of its own (a
    // 100 M-point file's peak, issue 16).
    auto r = spatial::estimateCurvature(cloud, *tree);
    if (!r) return r.error();
    return holding(m_dataset, new core::Array<float>(std::move(r.value())));
  });
  if (!estimated) return estimated.error();
  return std::span<const float>(estimated.value()->data(), estimated.value()->size());
}

std::shared_ptr<const spatial::KdTree> IndexCache::kdTree() {
  auto r = kdTreeOrError();
  return r ? r.value() : nullptr;
}

core::Result<std::shared_ptr<const spatial::NeighbourGraph>> IndexCache::neighbourGraph(core::ProgressSink* progress) {
  return get<spatial::NeighbourGraph>(
      m_graph, IndexKind::NeighbourGraph, [&]() -> core::Result<std::shared_ptr<const spatial::NeighbourGraph>> {
        auto tree = kdTreeOrError();
        if (!tree) return tree.error();
        auto graph = std::make_unique<spatial::NeighbourGraph>(*tree.value(), 16, progress);
        if (graph->empty() && m_dataset->cloud.pointCount() > 0) {
          return core::makeError(core::ErrorCode::Cancelled, "building the neighbour graph was cancelled");
        }
        return holding(m_dataset, graph.release());
      });
}

core::Result<std::shared_ptr<const selection::RegionHierarchy>> IndexCache::regionHierarchy(
    std::size_t map, selection::Similarity similarity, core::ProgressSink* progress) {
  Slot<selection::RegionHierarchy>* slot = nullptr;
  {
    const std::lock_guard lock(m_mutex);
    slot = &m_hierarchies[{map, similarity}];  // map nodes do not move
  }
  return get<selection::RegionHierarchy>(
      *slot, IndexKind::RegionHierarchy, [&]() -> core::Result<std::shared_ptr<const selection::RegionHierarchy>> {
        auto h = selection::RegionHierarchy::build(*m_dataset, map, similarity, progress);
        if (!h) return h.error();
        return holding(m_dataset, new selection::RegionHierarchy(std::move(h).value()));
      });
}

core::Result<std::shared_ptr<const selection::ScreenIndex>> IndexCache::screenIndex(
    const selection::Camera& camera, const selection::ViewOptions& options, core::ProgressSink* progress) {
  const std::lock_guard lock(m_screenMutex);
  const auto same = [](const selection::Camera& a, const selection::Camera& b) {
    return a.view == b.view && a.projection == b.projection && a.width == b.width && a.height == b.height;
  };
  if (m_screen.index && same(m_screen.camera, camera) && m_screen.options == options) {
    return m_screen.index;
  }
  const std::shared_ptr<const spatial::Octree> tree = octree();
  if (!tree) return core::makeError(core::ErrorCode::IoFailure, "the octree could not be built");
  // Another view's index goes before this one is built (to the spare, its points' memory given
  // back, unless a drag still holds it): a through index of every point in view and the next one
  // side by side were a tool's peak, 56 bytes a point at 106 M points (issue 16).
  m_screen.index.reset();
  std::unique_ptr<selection::ScreenIndex> index;
  {
    const std::lock_guard spare(m_spareScreen->mutex);
    index = std::move(m_spareScreen->index);
  }
  if (!index) index = std::make_unique<selection::ScreenIndex>();
  const auto toSpare = [](const std::shared_ptr<SpareScreenIndex>& spare, selection::ScreenIndex* p) {
    p->releasePointMemory();
    const std::lock_guard guard(spare->mutex);
    spare->index.reset(p);
  };
  if (auto s = index->build(camera, m_dataset->cloud, *tree, options, {}, progress); !s) {
    toSpare(m_spareScreen, index.release());
    return s.error();
  }
  m_screen = {camera, options,
              std::shared_ptr<const selection::ScreenIndex>(
                  index.release(), [keep = m_dataset, spare = m_spareScreen, toSpare](const selection::ScreenIndex* p) {
                    toSpare(spare, const_cast<selection::ScreenIndex*>(p));  // ours: made non-const above
                  })};
  const std::lock_guard counting(m_mutex);
  ++m_builds[IndexKind::ScreenIndex];
  return m_screen.index;
}

void IndexCache::launch(std::function<void()> work) {
  std::erase_if(m_workers, [](std::future<void>& w) { return w.wait_for(std::chrono::seconds(0)) == std::future_status::ready; });
  m_workers.push_back(std::async(std::launch::async, std::move(work)));
}

void IndexCache::prepare() {
  launch([this] {
    (void)octree();
    if (m_dataset->cloud.hasNormals()) (void)curvature();
    // A one-click holds one at a time (the growth's, the plane's continuation's, the sort's).
    core::preparePointFlags(m_dataset->cloud.pointCount(), 1);
  });
}

void IndexCache::prepareScreenIndex(const selection::Camera& camera, const selection::ViewOptions& options) {
  // One at a time, and only the latest: a camera that stops every few hundred milliseconds must
  // not queue builds faster than they finish.
  struct UntilOvertaken final : core::ProgressSink {
    UntilOvertaken(const IndexCache& owner, std::uint64_t mine) : cache(owner), request(mine) {}
    void report(double, std::string_view) override {}
    [[nodiscard]] bool isCancelRequested() const override {
      return request != cache.m_screenWanted || cache.m_closing;
    }
    const IndexCache& cache;
    std::uint64_t request;
  };
  const std::uint64_t mine = ++m_screenWanted;
  launch([this, camera, options, mine] {
    const std::lock_guard oneAtATime(m_screenPrepare);
    UntilOvertaken sink(*this, mine);
    if (sink.isCancelRequested()) return;
    (void)screenIndex(camera, options, &sink);
  });
}

void IndexCache::prepareRegionHierarchies(selection::Similarity similarity) {
  // Cancelled when the cache goes (the document closes): a build of a large map takes seconds.
  struct UntilClosing final : core::ProgressSink {
    explicit UntilClosing(const std::atomic<bool>& flag) : closing(flag) {}
    void report(double, std::string_view) override {}
    [[nodiscard]] bool isCancelRequested() const override { return closing; }
    const std::atomic<bool>& closing;
  };
  launch([this, similarity] {
    UntilClosing sink(m_closing);
    for (std::size_t map = 0; map < m_dataset->maps.size() && !m_closing; ++map) {
      (void)regionHierarchy(map, similarity, &sink);
    }
  });
}

std::size_t IndexCache::builds(IndexKind kind) const {
  const std::lock_guard lock(m_mutex);
  const auto it = m_builds.find(kind);
  return it == m_builds.end() ? 0 : it->second;
}

}  // namespace pcan::document
