#include "gui/viewer3d/draw_order.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

#include "core/vec.h"

namespace pcan::gui {

namespace {

// A step whose multiples spread evenly over a run of n (the golden ratio's fraction of n, made
// coprime to n so that r * step mod n is a permutation), and its inverse mod n.
std::uint32_t evenStep(std::uint32_t n) {
  auto step = static_cast<std::uint32_t>(std::llround(n * 0.6180339887498949));
  step = std::max(step, 1u);
  while (std::gcd(step, n) != 1) ++step;
  return step;
}

std::uint32_t inverseMod(std::uint32_t a, std::uint32_t n) {
  // Extended Euclid: t with a * t = 1 mod n (n = 1: every number is 0).
  std::int64_t t = 0, newT = 1, r = n, newR = a;
  while (newR != 0) {
    const std::int64_t q = r / newR;
    t = std::exchange(newT, t - q * newT);
    r = std::exchange(newR, r - q * newR);
  }
  return static_cast<std::uint32_t>((t % n + n) % n);
}

}  // namespace

template <typename F>
void DrawOrder::forEachPointsSlot(F&& f) const {
  const std::span<const std::uint32_t> order = m_octree->order();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_pages.size()), [&](const auto& range) {
    for (std::size_t k = range.begin(); k < range.end(); ++k) {
      const Page& page = m_pages[k];
      for (std::uint32_t j = 0, rank = 0; j < page.count; ++j) {
        f(order[page.begin + j], slotOfRank(page, rank));
        rank += page.stepInverse;  // rank = j * stepInverse mod count
        if (rank >= page.count) rank -= page.count;
      }
    }
  });
}

DrawOrder::DrawOrder(std::shared_ptr<const spatial::Octree> octree, std::uint32_t pagePoints)
    : m_octree(std::move(octree)) {
  const std::span<const spatial::Octree::Node> nodes = m_octree->nodes();
  pagePoints = std::max(pagePoints, 1u);
  // The runs, in the order's sequence: nodes of at most a page, or a page's worth of a leaf that
  // holds more (coincident points); then neighbours merged while they fit in a page.
  std::vector<Page> runs;
  const auto collect = [&](auto&& self, const spatial::Octree::Node& node) -> void {
    if (node.pointCount() == 0) return;
    if (node.pointCount() <= pagePoints || node.isLeaf()) {
      for (std::uint32_t b = node.begin; b < node.end; b += pagePoints) {
        const float diagonal = (node.bounds.max - node.bounds.min).norm();
        runs.push_back({node.bounds, diagonal * diagonal, b, std::min(node.end - b, pagePoints), 0, 0, {}});
      }
      return;
    }
    for (std::uint32_t c = 0; c < node.childCount; ++c) self(self, nodes[node.firstChild + c]);
  };
  collect(collect, m_octree->root());
  for (const Page& run : runs) {
    if (!m_pages.empty() && m_pages.back().count + run.count <= pagePoints) {
      Page& last = m_pages.back();
      last.bounds.min = last.bounds.min.cwiseMin(run.bounds.min);
      last.bounds.max = last.bounds.max.cwiseMax(run.bounds.max);
      last.count += run.count;
      last.extent += run.extent;
    } else {
      m_pages.push_back(run);
    }
  }
  for (Page& page : m_pages) {
    page.step = evenStep(page.count);
    page.stepInverse = inverseMod(page.step, page.count);
  }
  // Level by level, page after page.
  std::uint32_t next = 0;
  for (int level = 0; level < kLevels; ++level) {
    m_levelStart[level] = next;
    for (Page& page : m_pages) {
      page.levelSlot[level] = next;
      next += levelEnd(page.count, level) - levelEnd(page.count, level - 1);
    }
  }
  m_levelStart[kLevels] = next;
  m_slotOf.resize(m_octree->order().size());  // every point is in one page
  forEachPointsSlot([this](std::uint32_t point, std::uint32_t slot) { m_slotOf[point] = slot; });
}

std::pair<int, std::size_t> DrawOrder::locate(std::uint32_t slot) const {
  int level = kLevels - 1;
  while (slot < m_levelStart[level]) --level;
  // The last page whose part of the level begins at or before the slot (pages whose part is
  // empty begin where the next one does, and come before it).
  const auto after = std::upper_bound(m_pages.begin(), m_pages.end(), slot,
                                      [level](std::uint32_t s, const Page& page) { return s < page.levelSlot[level]; });
  return {level, static_cast<std::size_t>(after - m_pages.begin()) - 1};
}

std::size_t DrawOrder::pageOf(std::uint32_t slot) const { return locate(slot).second; }

std::uint32_t DrawOrder::pointAt(std::uint32_t slot) const {
  const auto [level, k] = locate(slot);
  const Page& page = m_pages[k];
  return pointOfRank(page, levelEnd(page.count, level - 1) + (slot - page.levelSlot[level]));
}

template <typename F>
void DrawOrder::forEachSlot(std::uint32_t first, std::uint32_t count, F&& f) const {
  const std::uint32_t end = first + count;
  for (int level = 0; level < kLevels; ++level) {
    const std::uint32_t lo = std::max(first, m_levelStart[level]), hi = std::min(end, m_levelStart[level + 1]);
    if (lo >= hi) continue;
    const std::size_t firstPage = pageOf(lo), lastPage = pageOf(hi - 1);
    const auto pagesFrom = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        const Page& page = m_pages[k];
        const std::uint32_t segment = page.levelSlot[level];
        const std::uint32_t length = levelEnd(page.count, level) - levelEnd(page.count, level - 1);
        const std::uint32_t a = std::max(lo, segment), b = std::min(hi, segment + length);
        if (a >= b) continue;
        const std::uint32_t rank = levelEnd(page.count, level - 1) + (a - segment);
        std::uint32_t entry = runEntry(page, rank) - page.begin;
        for (std::uint32_t slot = a; slot < b; ++slot) {
          f(slot, m_octree->order()[page.begin + entry]);
          entry += page.step;
          if (entry >= page.count) entry -= page.count;
        }
      }
    };
    if (hi - lo < (1u << 16)) {
      pagesFrom(firstPage, lastPage + 1);
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(firstPage, lastPage + 1),
                        [&](const auto& range) { pagesFrom(range.begin(), range.end()); });
    }
  }
}

template <typename T>
void DrawOrder::gather(std::span<const T> values, std::uint32_t first, std::uint32_t count, T* out) const {
  if (count == 0) return;
  if (first == 0 && count == size()) {
    // Every slot: each page's run read in order (the points' own order in space, so the values'
    // reads are near each other), each value written to its rank's slot.
    forEachPointsSlot([&](std::uint32_t point, std::uint32_t slot) { out[slot] = values[point]; });
    return;
  }
  forEachSlot(first, count, [&](std::uint32_t slot, std::uint32_t point) { out[slot - first] = values[point]; });
}

template void DrawOrder::gather(std::span<const core::Vec3f>, std::uint32_t, std::uint32_t, core::Vec3f*) const;
template void DrawOrder::gather(std::span<const core::Rgb8>, std::uint32_t, std::uint32_t, core::Rgb8*) const;
template void DrawOrder::gather(std::span<const std::uint32_t>, std::uint32_t, std::uint32_t, std::uint32_t*) const;
template void DrawOrder::gather(std::span<const std::uint8_t>, std::uint32_t, std::uint32_t, std::uint8_t*) const;

void DrawOrder::gather(const std::vector<bool>& flags, std::uint32_t first, std::uint32_t count, std::uint8_t* out) const {
  if (count == 0) return;
  if (first == 0 && count == size()) {
    forEachPointsSlot([&](std::uint32_t point, std::uint32_t slot) { out[slot] = flags[point] ? 1 : 0; });
    return;
  }
  forEachSlot(first, count, [&](std::uint32_t slot, std::uint32_t point) { out[slot - first] = flags[point] ? 1 : 0; });
}

std::vector<DrawOrder::Visible> DrawOrder::visiblePages(const Eigen::Matrix4f& localToClip, float maxZ) const {
  const spatial::Frustum frustum = spatial::Frustum::fromViewProjection(localToClip);
  const Eigen::Vector4f depthRow = localToClip.row(3);
  const bool perspective = depthRow.head<3>().squaredNorm() > 0;
  std::vector<Visible> visible;
  for (std::uint32_t k = 0; k < m_pages.size(); ++k) {
    const spatial::Aabb& box = m_pages[k].bounds;
    if (box.min.z() > maxZ) continue;
    bool outside = false;
    for (const Eigen::Vector4f& plane : frustum.planes) {
      // The box's corner furthest along the plane's normal: if even it is outside, all is.
      const Eigen::Vector3f far = (plane.head<3>().array() >= 0).select(box.max, box.min);
      if (plane.head<3>().dot(far) + plane[3] < 0) {
        outside = true;
        break;
      }
    }
    if (outside) continue;
    const Eigen::Vector3f centre = 0.5f * (box.min + box.max);
    const float extent = std::max(m_pages[k].extent, 1e-12f);
    float depth = 1, area = extent;
    if (perspective) {
      // A page the eye is in or near counts as one at a quarter of its size away.
      depth = depthRow.head<3>().dot(centre) + depthRow[3];
      const float distance = std::max({depth, 0.25f * (box.max - box.min).norm(), 1e-4f});
      area = std::max(extent / (distance * distance), 1e-12f);
    }
    visible.push_back({k, depth, area});
  }
  std::sort(visible.begin(), visible.end(), [](const Visible& a, const Visible& b) { return a.depth < b.depth; });
  return visible;
}

bool DrawOrder::shareBudget(std::span<Visible> visible, std::size_t budget) const {
  std::size_t total = 0;
  double densest = 0;  // points per unit of area of the densest page
  for (const Visible& v : visible) {
    total += m_pages[v.page].count;
    densest = std::max(densest, m_pages[v.page].count / static_cast<double>(v.area));
  }
  const auto shareAt = [&](double density, bool apply) {
    std::size_t sum = 0;
    for (Visible& v : visible) {
      const auto share = static_cast<std::uint32_t>(
          std::min<double>(m_pages[v.page].count, std::floor(density * static_cast<double>(v.area))));
      if (apply) v.share = share;
      sum += share;
    }
    return sum;
  };
  if (total <= budget) {
    for (Visible& v : visible) v.share = m_pages[v.page].count;
    return false;
  }
  // The density of points on screen that spends the budget: the shares grow with it.
  double low = 0, high = densest;
  for (int i = 0; i < 50; ++i) {
    const double middle = 0.5 * (low + high);
    (shareAt(middle, false) <= budget ? low : high) = middle;
  }
  shareAt(low, true);
  return true;
}

}  // namespace pcan::gui
