#include "spatial/kd_tree.h"

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace pcan::spatial {

namespace {
// nanoflann's dataset adaptor: three functions reading the cloud's positions in place.
struct CloudAdaptor {
  const core::PointCloud* cloud;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return cloud->pointCount(); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t dim) const {
    const core::Vec3f& p = cloud->positions[i];
    return dim == 0 ? p.x : (dim == 1 ? p.y : p.z);
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // let nanoflann compute it
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                  std::uint32_t>;
}  // namespace

struct KdTree::Impl {
  CloudAdaptor adaptor;
  Index index;
  Impl(const core::PointCloud& cloud, int leafSize)
      : adaptor{&cloud},
        index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(leafSize))) {
    index.buildIndex();
  }
};

KdTree::KdTree(const core::PointCloud& cloud, int leafSize) : m_impl(std::make_unique<Impl>(cloud, leafSize)) {}
KdTree::~KdTree() = default;

std::size_t KdTree::pointCount() const {
  return m_impl->adaptor.kdtree_get_point_count();
}

std::size_t KdTree::knn(const Eigen::Vector3f& query, std::size_t k, std::uint32_t* ids,
                        float* squaredDistances) const {
  if (k == 0 || pointCount() == 0) return 0;
  return m_impl->index.knnSearch(query.data(), k, ids, squaredDistances);
}

std::vector<Neighbour> KdTree::knn(const Eigen::Vector3f& query, std::size_t k) const {
  std::vector<std::uint32_t> ids(k);
  std::vector<float> d(k);
  const std::size_t n = knn(query, k, ids.data(), d.data());
  std::vector<Neighbour> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = {ids[i], d[i]};
  return out;
}

std::vector<Neighbour> KdTree::radius(const Eigen::Vector3f& query, float radiusM) const {
  std::vector<Neighbour> out;
  radius(query, radiusM, out, true);
  return out;
}

void KdTree::radius(const Eigen::Vector3f& query, float radiusM, std::vector<Neighbour>& out,
                    bool sortByDistance) const {
  out.clear();
  if (pointCount() == 0 || !(radiusM >= 0)) return;
  thread_local std::vector<std::pair<std::uint32_t, float>> found;
  found.clear();
  // L2_Simple works on squared distances, so the radius is given squared; nanoflann keeps points
  // strictly inside it, so the next float up makes the promised "<=".
  const float limit = std::nextafter(radiusM * radiusM, std::numeric_limits<float>::infinity());
  m_impl->index.radiusSearch(query.data(), limit, found, nanoflann::SearchParams(32, 0.0f, sortByDistance));
  out.resize(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) out[i] = {found[i].first, found[i].second};
}

}  // namespace pcan::spatial
