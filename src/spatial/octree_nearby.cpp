// Octree::knnAlong. A growth's queries come a neighbourhood at a time, so a run of consecutive
// queries a few k-th distances apart shares most of its neighbours: the points of the run's box,
// grown by a margin, are gathered once (one descent of the tree for the run, not one a query), and
// each query's k nearest are found among them by a scan the compiler vectorises. Every point left
// out lies outside the box, so farther from a query than the box's nearest wall: the answer is
// exact wherever the k-th found lies nearer than that wall, and a knnNear answers elsewhere (the
// first query, a change of density, a query near the box's edge).
#include <algorithm>
#include <cmath>
#include <limits>

#include "spatial/kd_tree_search.h"
#include "spatial/octree.h"

namespace pcan::spatial {

namespace {

// A run's shape, in units of the last k-th distance r: its queries lie within a box of side
// kSpan * r, grown by kMargin * r for the gathering. On a surface the candidates a query scans grow
// as (span + 2 margin)^2 / span, least at span = 2 margin; the margin makes a query's k-th rarely
// reach a wall (measured on a 5 M-point floor: 3 and 1.5 best of spans 2-6 and margins 1.2-2;
// a margin of 1.2 sends one query in 25 to knnNear).
constexpr float kSpan = 3.0f;
constexpr float kMargin = 1.5f;
constexpr std::size_t kMaxRun = 64;
// A query's k-th distance is near the last one's: the nearest are first looked for within this
// many times it (the few found need few replacements; the triangle inequality's bound, the last
// k-th plus the step, holds twice as many on a surface), and within that bound where too few lie.
constexpr float kTight = 1.15f;

// The k nearest of q among the first m candidates, below the bound, in any order; the count.
template <std::size_t K>
std::size_t nearestAmong(NearbyWalk& w, std::size_t m, const Eigen::Vector3f& q, std::size_t k, float tight,
                         float bound, std::uint32_t* ids) {
  const float qx = q.x(), qy = q.y(), qz = q.z();
  const float* x = w.x.data();
  const float* y = w.y.data();
  const float* z = w.z.data();
  float* d = w.candidateDistances.data();
  for (std::size_t c = 0; c < m; ++c) {  // the same float operations as the tree's leaves
    const float dx = x[c] - qx, dy = y[c] - qy, dz = z[c] - qz;
    d[c] = dx * dx + dy * dy + dz * dz;
  }
  std::uint32_t* below = w.below.data();
  const auto keepBelow = [&](float b) {
    std::size_t count = 0;
    for (std::size_t c = 0; c < m; ++c) {
      below[count] = static_cast<std::uint32_t>(c);
      count += d[c] < b ? 1 : 0;
    }
    return count;
  };
  std::size_t count = tight < bound ? keepBelow(tight) : 0;
  if (count >= k) {
    bound = tight;
  } else {
    count = keepBelow(bound);
  }
  detail::NearestKAnyOrder<K> nearest(k, ids, w.distances.data(), bound);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t c = below[i];
    if (d[c] < nearest.bound()) nearest.add(d[c], w.candidates[c]);
  }
  return nearest.size();
}

std::size_t nearestAmong(NearbyWalk& w, std::size_t m, const Eigen::Vector3f& q, std::size_t k, float tight,
                         float bound, std::uint32_t* ids) {
  return k == 16 ? nearestAmong<16>(w, m, q, k, tight, bound, ids) : nearestAmong<0>(w, m, q, k, tight, bound, ids);
}

// The distance from q to the nearest wall of the box it lies in, less what float rounding of the
// walls and of the distances may take away.
float wallDistance(const Aabb& box, const Eigen::Vector3f& q) {
  const float wall = std::min((q - box.min).minCoeff(), (box.max - q).minCoeff());
  const float magnitude = std::max(box.min.cwiseAbs().maxCoeff(), box.max.cwiseAbs().maxCoeff());
  return wall - 8 * std::numeric_limits<float>::epsilon() * magnitude;
}

}  // namespace

void Octree::knnAlong(std::span<const Eigen::Vector3f> queries, std::size_t k, std::uint32_t* ids,
                      std::uint32_t* counts, NearbyWalk& walk) const {
  const std::size_t want = std::min(k, pointCount());  // ids keeps the caller's k a query
  walk.distances.resize(want);
  for (std::size_t j = 0; j < queries.size();) {
    if (want == 0 || !(walk.lastReach > 0) || !queries[j].allFinite()) {
      counts[j] = static_cast<std::uint32_t>(knnStep(queries[j], want, ids + j * k, walk));
      ++j;
      continue;
    }
    // The run: the queries that follow within the span, non-finite ones ending it.
    const float span = kSpan * walk.lastReach, margin = kMargin * walk.lastReach;
    Aabb run{queries[j], queries[j]};
    std::size_t end = j + 1;
    for (; end < queries.size() && end - j < kMaxRun; ++end) {
      const Eigen::Vector3f& q = queries[end];
      if (!q.allFinite()) break;
      const Eigen::Vector3f lo = run.min.cwiseMin(q), hi = run.max.cwiseMax(q);
      if ((hi - lo).maxCoeff() > span) break;
      run = {lo, hi};
    }
    const Aabb box{run.min.array() - margin, run.max.array() + margin};
    const std::size_t m = gather(box, walk);
    for (; j < end; ++j) {
      const Eigen::Vector3f& q = queries[j];
      std::uint32_t* out = ids + j * k;
      const float reach = (walk.lastReach + (q - walk.last).norm()) * (1 + 1e-5f) + 1e-6f;
      const float tight = walk.lastReach * kTight;
      std::size_t found = nearestAmong(walk, m, q, want, tight * tight, reach * reach, out);
      if (found < want) found = nearestAmong(walk, m, q, want, kNoBound, kNoBound, out);
      const float kth = found == want ? std::sqrt(*std::max_element(walk.distances.begin(), walk.distances.end())) : 0;
      if (found < want || !(kth * (1 + 1e-5f) < wallDistance(box, q))) {
        counts[j] = static_cast<std::uint32_t>(knnStep(q, want, out, walk));
        continue;
      }
      counts[j] = static_cast<std::uint32_t>(want);
      walk.last = q;
      walk.lastReach = kth;
    }
  }
}

}  // namespace pcan::spatial
