// The property test of issue 5: a random session of 10 000 operations (every kind, refused ones
// included, undo and redo among them) keeps the invariants after every step; undoing all of it
// gives the initial state, redoing all the final one; and the changes it reported, replayed on a
// fresh annotation, give the final state too (what the journal relies on).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <random>

#include "annotation/annotation.h"

namespace pcan::annotation {
namespace {

constexpr std::size_t kPoints = 3000;
const std::vector<std::uint64_t> kMaps{400, 250};

// Every point in no group or an existing one, counts right, pixels sorted, unique and on the maps.
void expectInvariants(const Annotation& a, int step) {
  std::map<std::uint32_t, std::size_t> counts;
  for (std::uint32_t g : a.pointGroups()) {
    if (g == core::kNoGroup) continue;
    ASSERT_NE(a.group(g), nullptr) << "step " << step;
    ++counts[g];
  }
  for (const auto& [id, g] : a.groups()) {
    ASSERT_EQ(g.pointCount, counts[id]) << "step " << step << " group " << id;
    for (std::size_t i = 0; i < g.invalidPixels.size(); ++i) {
      const core::InvalidPixelRef& p = g.invalidPixels[i];
      ASSERT_TRUE(p.map < kMaps.size() && p.pixel < kMaps[p.map]) << "step " << step;
      if (i > 0) {
        ASSERT_TRUE(pixelBefore(g.invalidPixels[i - 1], p)) << "step " << step;
      }
    }
  }
}

// A fingerprint of the whole state (FNV-1a over every field), to compare thousands of states.
std::uint64_t fingerprint(const Annotation& a) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&](const void* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  };
  for (const auto& [id, g] : a.groups()) {
    const GroupAttributes& t = g.attributes;
    const std::array<std::uint32_t, 6> fields{id, t.colour.r + 256u * t.colour.g + 65536u * t.colour.b, t.locked,
                                              t.visible, t.selected, t.primitive ? 1u + static_cast<unsigned>(t.primitive->type) : 0u};
    mix(fields.data(), sizeof fields);
    mix(t.name.data(), t.name.size());
    mix(t.label.data(), t.label.size());
    if (t.primitive) mix(t.primitive->parameters.data(), sizeof t.primitive->parameters);
    mix(g.invalidPixels.data(), g.invalidPixels.size() * sizeof(core::InvalidPixelRef));
  }
  mix(a.pointGroups().data(), a.pointGroups().size_bytes());
  return h;
}

class Session {
 public:
  explicit Session(std::uint32_t seed) : m_rng(seed) {}

  // One random operation; returns whether it was an edit that must respect locks.
  bool step(Annotation& a) {
    const int kind = pick(0, 99);
    std::vector<std::uint32_t> ids = someGroups(a);
    const std::uint32_t any = anyGroup(a);
    if (kind < 8) return (void)a.createGroup(), false;
    if (kind < 12) return (void)a.deleteGroup(any), true;
    if (kind < 13) return (void)a.clearAll(), true;
    if (kind < 16) return (void)a.rename(any, pick(0, 9) ? "name " + std::to_string(pick(0, 99)) : ""), false;
    if (kind < 20) return (void)a.setLabel(ids, pick(0, 4) ? "label " + std::to_string(pick(0, 5)) : ""), false;
    if (kind < 22) return (void)a.setColour(any, core::Rgb8{static_cast<std::uint8_t>(pick(0, 255)), 1, 2}), false;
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
    if (kind < 65) return (void)a.remove(any, somePoints(), somePixels()), true;
    if (kind < 69) return (void)a.unite(ids), true;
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

TEST(AnnotationProperty, TenThousandRandomOperationsUndoAndRedoExactly) {
  Annotation a(kPoints, kMaps);
  const core::Labelling initial = a.toLabelling();
  std::vector<Change> journal;  // what a journal would write: forward changes only
  a.setChangeSink([&](const Change& c, bool forward) { journal.push_back(forward ? c : inverted(c)); });
  Session session(20261215);
  int refused = 0;
  // The state before each step of the undo stack, kept in step with it.
  std::vector<std::uint64_t> beforeStep;
  for (int i = 0; i < 10000; ++i) {
    const core::Labelling before = a.toLabelling();
    const std::uint64_t print = fingerprint(a);
    const std::size_t steps = a.undoSteps().size(), recorded = journal.size();
    const bool edit = session.step(a);
    expectInvariants(a, i);
    if (journal.size() == recorded) {  // refused or a no-op: nothing changed, no step
      ASSERT_TRUE(a.toLabelling() == before) << "step " << i;
      ASSERT_EQ(a.undoSteps().size(), steps) << "step " << i;
      ++refused;
      continue;
    }
    if (a.undoSteps().size() < steps) {
      ASSERT_EQ(fingerprint(a), beforeStep.back()) << "step " << i << ": an undo";
      beforeStep.pop_back();
    } else {
      beforeStep.push_back(print);
    }
    if (!edit) continue;
    for (std::size_t p = 0; p < kPoints; ++p) {  // points of locked groups stayed
      const std::uint32_t was = before.pointGroup[p];
      const core::GroupRecord* g = was == core::kNoGroup ? nullptr : before.findGroup(was);
      if (g && g->isLocked) {
        ASSERT_EQ(a.pointGroups()[p], was) << "step " << i << " point " << p;
      }
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
  EXPECT_GT(refused, 100);  // the session did try bad and locked operations
  const core::Labelling final = a.toLabelling();
  EXPECT_GT(final.groups.size(), 0u);
  Annotation replayed(kPoints, kMaps);
  for (const Change& c : journal) ASSERT_TRUE(replayed.applyChange(c).ok());
  EXPECT_TRUE(replayed.toLabelling() == final);
  // Undo all, through every state the session passed on its way (so every step's backward
  // application is checked, not only the end), then redo all through them again.
  ASSERT_EQ(beforeStep.size(), a.undoSteps().size());
  std::vector<std::uint64_t> afterStep;
  while (a.canUndo()) {
    afterStep.push_back(fingerprint(a));
    ASSERT_TRUE(a.undo().ok());
    ASSERT_EQ(fingerprint(a), beforeStep.back()) << beforeStep.size() << " steps from the start";
    beforeStep.pop_back();
  }
  EXPECT_TRUE(a.toLabelling() == initial);
  while (a.canRedo()) {
    ASSERT_TRUE(a.redo().ok());
    ASSERT_EQ(fingerprint(a), afterStep.back());
    afterStep.pop_back();
  }
  EXPECT_TRUE(a.toLabelling() == final);
}

}  // namespace
}  // namespace pcan::annotation
