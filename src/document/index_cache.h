#pragma once
// IndexCache: the spatial indexes of one dataset, built once and shared by every later query
// (issue 13): the octree (screen tools, shapes, and since issue 16 the neighbour queries of the
// object and completion tools and the curvature estimate: no copy of the positions), each panoramic
// map's region hierarchy per similarity mode (region growing), and the neighbour graph over a k-d
// tree (built only for it: 20 bytes a point).
//
// Lifetimes cannot dangle: the cache holds the dataset by shared_ptr (it never moves), and hands
// out indexes by shared_ptr, so an index outlives neither its data nor a caller still using it.
// Each index is built on first use, on the caller's thread, or ahead of use by prepare() on a
// worker; a query for one that is being built waits for that build and never starts another.
// A failed or cancelled build is not kept: the next query builds again.
//
// Thread-safe: any thread may query; builds read only the immutable dataset.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <span>
#include <mutex>
#include <utility>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"
#include "selection/region_hierarchy.h"
#include "selection/screen_index.h"
#include "spatial/kd_tree.h"
#include "spatial/neighbour_graph.h"
#include "spatial/octree.h"

namespace pcan::document {

enum class IndexKind { Octree, KdTree, NeighbourGraph, RegionHierarchy, ScreenIndex, Curvature };

class IndexCache {
 public:
  explicit IndexCache(std::shared_ptr<const core::Dataset> dataset);
  IndexCache(const IndexCache&) = delete;
  IndexCache& operator=(const IndexCache&) = delete;
  ~IndexCache();  // waits for the builds prepare() started

  [[nodiscard]] const core::Dataset& dataset() const { return *m_dataset; }

  [[nodiscard]] std::shared_ptr<const spatial::Octree> octree();
  [[nodiscard]] std::shared_ptr<const spatial::KdTree> kdTree();  // null when it could not be built
  [[nodiscard]] core::Result<std::shared_ptr<const spatial::KdTree>> kdTreeOrError();
  // Each point's curvature, which the one-click tools need: the cloud's own, or, for a file that
  // gave normals without it (what other programs write), estimated over the octree and kept here
  // (the file's normals stay). An error when the cloud has no normals. prepare() builds it.
  [[nodiscard]] core::Result<std::span<const float>> curvature();
  // Every point's 16 nearest (spatial/neighbour_graph.h); cancelled through `progress`.
  [[nodiscard]] core::Result<std::shared_ptr<const spatial::NeighbourGraph>> neighbourGraph(
      core::ProgressSink* progress = nullptr);
  [[nodiscard]] core::Result<std::shared_ptr<const selection::RegionHierarchy>> regionHierarchy(
      std::size_t map, selection::Similarity similarity, core::ProgressSink* progress = nullptr);

  // The screen index of the current camera (the last one asked for, with its view options):
  // kept while the camera stays, built again when it moves (the screen tools of one view share it).
  // A build cancelled through `progress` keeps nothing.
  [[nodiscard]] core::Result<std::shared_ptr<const selection::ScreenIndex>> screenIndex(
      const selection::Camera& camera, const selection::ViewOptions& options, core::ProgressSink* progress = nullptr);

  // Builds the octree and the curvature (when the file gave none) on a worker now, so that the
  // first tool does not wait.
  void prepare();
  // Builds the screen index of `camera` on a worker now (the window, when its camera comes to rest
  // with a screen tool chosen): the press that starts a rectangle or lasso then finds it built.
  // A query meanwhile waits for it; a request that a newer one overtakes is dropped, or its build
  // cancelled if it has begun (the camera moved again).
  void prepareScreenIndex(const selection::Camera& camera, const selection::ViewOptions& options);
  // Builds every map's region hierarchy in `similarity` on a worker now, one map after another
  // (the region tool's first press then does not wait); given up when the cache is destroyed.
  void prepareRegionHierarchies(selection::Similarity similarity);
  // How many builds of a kind have finished (tests: a hundred queries, one build).
  [[nodiscard]] std::size_t builds(IndexKind kind) const;

 private:
  // One index: empty, being built (the future not ready), or built.
  template <typename T>
  struct Slot {
    std::shared_future<core::Result<std::shared_ptr<const T>>> result;
  };
  template <typename T>
  core::Result<std::shared_ptr<const T>> get(Slot<T>& slot, IndexKind kind,
                                             const std::function<core::Result<std::shared_ptr<const T>>()>& build);

  std::shared_ptr<const core::Dataset> m_dataset;
  mutable std::mutex m_mutex;
  Slot<spatial::Octree> m_octree;
  Slot<spatial::KdTree> m_kdTree;
  Slot<core::Array<float>> m_curvature;
  Slot<spatial::NeighbourGraph> m_graph;
  std::map<std::pair<std::size_t, selection::Similarity>, Slot<selection::RegionHierarchy>> m_hierarchies;
  std::map<IndexKind, std::size_t> m_builds;
  struct CurrentScreen {
    selection::Camera camera;
    selection::ViewOptions options;
    std::shared_ptr<const selection::ScreenIndex> index;
  };
  std::mutex m_screenMutex;  // one screen index built at a time
  CurrentScreen m_screen;
  // The last screen index nobody holds any more, its memory per point given back: the next build
  // reuses its buffers per pixel and per thread (fresh pages cost more than the build's work).
  // Shared with the indexes' deleters, which may run after the cache is gone.
  struct SpareScreenIndex {
    std::mutex mutex;
    std::unique_ptr<selection::ScreenIndex> index;
  };
  std::shared_ptr<SpareScreenIndex> m_spareScreen = std::make_shared<SpareScreenIndex>();
  std::vector<std::future<void>> m_workers;
  void launch(std::function<void()> work);  // onto m_workers, the finished ones dropped first
  std::atomic<bool> m_closing{false};  // the workers' builds that can stop, stop
  std::atomic<std::uint64_t> m_screenWanted{0};  // prepareScreenIndex's latest request
  std::mutex m_screenPrepare;                     // its builds, one at a time
};

}  // namespace pcan::document
