#pragma once
// RegionHierarchy: every region growing of one panoramic map in one similarity mode, at once
// (issue 4, tool 7; region_growing.h uses it).
//
// The thesis's region at threshold t from seed s is the set of pixels joined to s by a path of
// 8-neighbour steps each at most t apart (colour distance or normal angle): the connected
// component of s among the map's neighbour pairs of cost <= t. Kruskal's algorithm over all the
// pairs in order of cost builds those components for every t and every seed: each union is a node
// of a binary tree (its cost, its two parts), whose leaves are the pixels. Laid out in the tree's
// depth-first order, each node's pixels are one contiguous run, so the region of any seed at any
// threshold is one run of pixelOrder(): the run of the highest ancestor of the seed's leaf whose
// cost is within the threshold. Built once per map and mode (the GUI does it in the background
// when a map loads), every click and every drag after that is a walk up the tree and a binary
// search. Ouzounis and Soille call this the alpha-tree of the image.
//
// Costs are the integer keys of similarity_keys.h: colour regions are exact; normal regions are
// within 0.01 degree (the angle is rounded up to a hundredth). Two valid pixels whose points are
// separated by a range jump (spatial/range_jump.h, the test the grid normals use) are no pair in
// either mode: they show two surfaces, however alike in normal or colour (a table top and the
// floor past its edge). In normal mode invalid pixels (no point, no normal) join nothing; in colour
// mode they join by colour, jump or not, having no depth to test. Neighbours do not wrap around
// the azimuth seam, as in the thesis. The dataset must outlive the hierarchy; building it does
// not change it.

#include <cstdint>
#include <span>
#include <vector>

#include "core/array.h"
#include "core/dataset.h"
#include "core/error.h"
#include "core/progress.h"

namespace pcan::selection {

enum class Similarity { Colour, Normal };

class RegionHierarchy {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // Normal mode needs cloud normals. Cancelling (through progress) gives an error.
  [[nodiscard]] static core::Result<RegionHierarchy> build(const core::Dataset& dataset, std::size_t mapIndex,
                                                           Similarity similarity,
                                                           core::ProgressSink* progress = nullptr);

  [[nodiscard]] Similarity similarity() const { return m_similarity; }
  [[nodiscard]] const core::PanoramicMap& map() const { return *m_map; }
  [[nodiscard]] std::size_t pixelCount() const { return m_order.size(); }

  // Nodes: pixels are the leaves 0 .. pixelCount() - 1, unions follow. parent() is kNone at a
  // root; a union's key is at least each of its children's.
  [[nodiscard]] std::uint32_t parent(std::uint32_t node) const { return m_parent[node]; }
  [[nodiscard]] std::uint32_t key(std::uint32_t unionNode) const { return m_key[unionNode - pixelCount()]; }
  // The highest ancestor-or-self of a union node with the same key: where a walk up may jump.
  [[nodiscard]] std::uint32_t sameKeyTop(std::uint32_t unionNode) const { return m_top[unionNode - pixelCount()]; }
  // A node's pixels: pixelOrder()[first, first + size).
  [[nodiscard]] std::uint32_t first(std::uint32_t node) const { return m_first[node]; }
  [[nodiscard]] std::uint32_t size(std::uint32_t node) const {
    return node < pixelCount() ? 1 : m_size[node - pixelCount()];
  }
  // Every pixel (row-major index), in the tree's depth-first order.
  [[nodiscard]] std::span<const std::uint32_t> pixelOrder() const { return {m_order.data(), m_order.size()}; }

 private:
  Similarity m_similarity = Similarity::Colour;
  const core::PanoramicMap* m_map = nullptr;
  core::Array<std::uint32_t> m_parent, m_first;  // per node
  core::Array<std::uint32_t> m_key, m_size, m_top;  // per union
  core::Array<std::uint32_t> m_order;               // per pixel
};

}  // namespace pcan::selection
