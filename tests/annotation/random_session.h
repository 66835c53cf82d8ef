#pragma once
// Test helper: a random annotation session over a 3 000-point dataset with two maps. Every kind of
// operation, with some bad input (unknown groups, points and pixels out of range, an import of
// another dataset's annotation) and undo and redo among them; deterministic for a seed, so a
// session can be run again to find the state after any step.

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "annotation/annotation.h"

namespace pcan::annotation::test {

inline constexpr std::size_t kPoints = 3000;
inline const std::vector<std::uint64_t> kMaps{400, 250};

class Session {
 public:
  explicit Session(std::uint32_t seed) : m_rng(seed) {}

  // One random operation; returns whether it was an edit that must respect locks.
  bool step(Annotation& a) {
    const int kind = pick(0, 99);
    std::vector<std::uint32_t> ids = someGroups(a);
    const std::uint32_t any = anyGroup(a);
    if (kind < 8) return (void)a.createGroup(), false;
    if (kind < 10) return (void)a.deleteGroup(any), true;
    if (kind < 12) return (void)a.deleteGroups(ids), true;
    if (kind < 13) return (void)a.clearAll(), true;
    if (kind < 16) return (void)a.rename(any, pick(0, 9) ? "name " + std::to_string(pick(0, 99)) : ""), false;
    if (kind < 20) return (void)a.setLabel(ids, pick(0, 4) ? "label " + std::to_string(pick(0, 5)) : ""), false;
    if (kind < 22) return (void)a.setColour(ids, core::Rgb8{static_cast<std::uint8_t>(pick(0, 255)), 1, 2}), false;
    if (kind < 27) return (void)a.setLocked(ids, pick(0, 2) == 0), false;
    if (kind < 29) return (void)a.setSelected(ids, pick(0, 1) == 0), false;
    if (kind < 30) return (void)a.setVisible(ids, pick(0, 1) == 0), false;
    if (kind < 32) {
      core::Primitive p;
      p.type = core::PrimitiveType::Sphere;
      p.parameters = {1, 2, 3, 0.5 * pick(1, 4)};
      return (void)a.setPrimitive(any, pick(0, 3) ? std::optional(p) : std::nullopt), false;
    }
    if (kind < 55) return (void)a.add(any, somePoints(), somePixels()), true;
    if (kind < 62) return (void)a.remove(any, somePoints(), somePixels()), true;
    if (kind < 65) return (void)a.removeFromGroups(somePoints(), somePixels()), true;
    if (kind < 68) return (void)a.unite(ids), true;
    if (kind < 69) {
      std::vector<NewGroup> made(static_cast<std::size_t>(pick(1, 3)));
      for (NewGroup& g : made) {
        g.points = somePoints();
        g.pixels = somePixels();
      }
      return (void)a.createGroups(made, "segment"), true;
    }
    if (kind < 70) return (void)a.replaceAll(randomLabelling(a)), false;
    if (kind < 85) return (void)a.undo(), false;
    return (void)a.redo(), false;
  }

 private:
  int pick(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(m_rng); }
  // A group id, now and then one that does not exist.
  std::uint32_t anyGroup(const Annotation& a) {
    if (a.groups().empty() || pick(0, 19) == 0) return static_cast<std::uint32_t>(pick(0, 200));
    auto it = a.groups().begin();
    std::advance(it, pick(0, static_cast<int>(a.groups().size()) - 1));
    return it->first;
  }
  std::vector<std::uint32_t> someGroups(const Annotation& a) {
    std::vector<std::uint32_t> ids;
    for (int i = pick(1, 3); i > 0; --i) ids.push_back(anyGroup(a));
    return ids;
  }
  // A run or a scatter of points, a few out of range now and then.
  std::vector<std::uint32_t> somePoints() {
    std::vector<std::uint32_t> ids;
    if (pick(0, 1)) {
      const int begin = pick(0, static_cast<int>(kPoints) - 1), length = pick(0, 800);
      for (int i = begin; i < std::min<int>(begin + length, kPoints); ++i) ids.push_back(static_cast<std::uint32_t>(i));
    } else {
      for (int i = pick(0, 300); i > 0; --i) ids.push_back(static_cast<std::uint32_t>(pick(0, kPoints - 1)));
    }
    if (pick(0, 49) == 0) ids.push_back(static_cast<std::uint32_t>(kPoints + pick(0, 5)));
    return ids;
  }
  std::vector<core::InvalidPixelRef> somePixels() {
    std::vector<core::InvalidPixelRef> pixels;
    for (int i = pick(0, 2) ? 0 : pick(1, 40); i > 0; --i) {
      const auto map = static_cast<std::uint16_t>(pick(0, 1));
      pixels.push_back({map, static_cast<std::uint32_t>(pick(0, static_cast<int>(kMaps[map]) - (pick(0, 99) ? 1 : 0)))});
    }
    return pixels;
  }
  core::Labelling randomLabelling(const Annotation& a) {
    core::Labelling l;
    const auto base = static_cast<std::uint32_t>(pick(1, 500));
    for (std::uint32_t k = 0; k < 3; ++k) {
      core::GroupRecord r;
      r.id = base + 7 * k;
      r.name = "imported " + std::to_string(k);
      r.invalidPixels = {{0, k}, {1, 2 * k}};
      l.groups.push_back(r);
    }
    l.pointGroup.resize(pick(0, 30) ? a.pointCount() : a.pointCount() + 1);  // sometimes another dataset's
    for (auto& g : l.pointGroup) g = pick(0, 3) ? core::kNoGroup : base + 7 * static_cast<std::uint32_t>(pick(0, 2));
    return l;
  }
  std::mt19937 m_rng;
};

}  // namespace pcan::annotation::test
