#pragma once
// Consistent normal orientation for clouds without scanner positions (issue 3), after Hoppe et al.
// (1992), as Open3D's OrientNormalsConsistentTangentPlane and CGAL's mst_orient_normals do: a
// minimum spanning tree of the k-nearest-neighbour graph weighted by 1 - |n_i . n_j| is grown from
// a seed, and each point's normal is flipped to agree with its parent's, so that signs travel
// along the smoothest paths and not across sharp edges.
//
// Every connected part of the graph gets its own tree, seeded at its lowest point (smallest z),
// whose normal is turned up (+z): right for floors and ground, the usual case of a scan; a sign
// per part can still come out wrong (a box seen from inside and outside at once). Weights are
// bucketed (128 steps of sqrt(w)), which orders nearly parallel normals finely and costs O(1) per
// edge. Thin sheets whose two faces are within k neighbours of each other can receive the wrong
// sign on one face; a viewpoint (normal_estimation.h) is then the better choice.

#include <cstddef>

#include "core/error.h"
#include "core/point_cloud.h"
#include "core/progress.h"
#include "spatial/kd_tree.h"

namespace pcan::spatial {

struct PropagationReport {
  std::size_t components = 0;  // separately seeded parts
  std::size_t flipped = 0;     // normals whose sign changed
};

// cloud.normals must be present; `tree` built over cloud. Cancelled: normals unchanged.
[[nodiscard]] core::Result<PropagationReport> orientNormalsByPropagation(core::PointCloud& cloud, const KdTree& tree,
                                                                         int neighbourCount = 16,
                                                                         core::ProgressSink* progress = nullptr);

}  // namespace pcan::spatial
