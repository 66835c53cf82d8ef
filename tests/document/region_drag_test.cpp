// RegionDrag: the window's press-and-drag region growing through the document, against the
// selection module's one-shot growth (the thesis's region at each threshold) on a real PTX.
#include "document/region_drag.h"

#include <gtest/gtest.h>

#include "selection/region_growing.h"
#include "support/test_support.h"

namespace pcan::document {
namespace {

std::unique_ptr<Document> openSample(const test::TempDir& dir) {
  OpenOptions o;
  o.stateFolder = dir.path("state");
  auto doc = Document::open({PCAN_SAMPLE_PTX}, o);  // normals estimated: normal mode needs them
  EXPECT_TRUE(doc.ok()) << doc.error().describe();
  return doc ? std::move(doc).value() : nullptr;
}

TemporarySelection regionAt(const Document& doc, std::size_t map, std::uint32_t pixel, double threshold,
                            selection::Similarity similarity) {
  const std::uint32_t cols = doc.dataset().maps[map].cols;
  auto g = selection::RegionGrowth::grow(doc.dataset(), map, pixel / cols, pixel % cols, similarity);
  EXPECT_TRUE(g.ok());
  const selection::PixelSelection s = g.value().at(threshold);
  TemporarySelection t{s.points, {}};
  for (std::uint32_t p : s.invalidPixels) t.pixels.push_back({static_cast<std::uint16_t>(map), p});
  return t;
}

// A valid pixel in the middle of map `map`.
std::uint32_t middlePixel(const Document& doc, std::size_t map) {
  const core::PanoramicMap& m = doc.dataset().maps[map];
  for (auto p = static_cast<std::uint32_t>(m.pixelCount() / 2); p < m.pixelCount(); ++p) {
    if (m.pointIndex[p] >= 0) return p;
  }
  return 0;
}

TEST(RegionDrag, TheSelectionFollowsTheThresholdUpAndBackDownAsTheThesisGrowsIt) {
  test::TempDir dir;
  auto doc = openSample(dir);
  ASSERT_TRUE(doc);
  for (const selection::Similarity similarity : {selection::Similarity::Colour, selection::Similarity::Normal}) {
    const std::size_t map = doc->dataset().maps.size() - 1;
    const std::uint32_t seed = middlePixel(*doc, map);
    doc->clearSelection();
    auto drag = RegionDrag::start(*doc, map, seed, similarity, selection::CombineMode::Replace);
    ASSERT_TRUE(drag.ok()) << drag.error().describe();
    EXPECT_TRUE(doc->selection().empty()) << "nothing until the first step";
    const double top = similarity == selection::Similarity::Colour ? 120 : 40;
    std::size_t grown = 0;
    for (const double t : {0.0, top / 8, top / 4, top / 2, top, top / 4}) {  // up, then back
      drag.value().dragTo(t);
      const TemporarySelection expected = regionAt(*doc, map, seed, t, similarity);
      ASSERT_EQ(doc->selection(), expected) << "threshold " << t;
      grown = std::max(grown, expected.points.size());
    }
    EXPECT_GT(grown, 1000u) << "the drag grew a region worth the name";
    // A step within the same region changes nothing and tells so.
    EXPECT_FALSE(drag.value().dragTo(top / 4));
  }
}

TEST(RegionDrag, ShiftAndAltMeetTheRegionWithTheSelectionOfThePress) {
  test::TempDir dir;
  auto doc = openSample(dir);
  ASSERT_TRUE(doc);
  const std::size_t map = doc->dataset().maps.size() - 1;
  const std::uint32_t seed = middlePixel(*doc, map);
  const TemporarySelection big = regionAt(*doc, map, seed, 60, selection::Similarity::Colour);
  const TemporarySelection small = regionAt(*doc, map, seed, 15, selection::Similarity::Colour);
  ASSERT_GT(big.points.size(), small.points.size() + 100);
  ASSERT_GT(small.points.size(), 100u);
  // Some points elsewhere, then a region added to them: both, at every step.
  TemporarySelection elsewhere;
  for (std::uint32_t p = 0; p < 50; ++p) elsewhere.points.push_back(p);
  doc->select(elsewhere, selection::CombineMode::Replace);
  auto add = RegionDrag::start(*doc, map, seed, selection::Similarity::Colour, selection::CombineMode::Add);
  ASSERT_TRUE(add.ok());
  add.value().dragTo(60);
  EXPECT_EQ(doc->selection(), combine(elsewhere, big, selection::CombineMode::Add));
  add.value().dragTo(15);
  EXPECT_EQ(doc->selection(), combine(elsewhere, small, selection::CombineMode::Add)) << "dragged back: smaller again";
  // Taking a region away from the big one leaves the ring between them.
  doc->select(big, selection::CombineMode::Replace);
  auto subtract = RegionDrag::start(*doc, map, seed, selection::Similarity::Colour, selection::CombineMode::Subtract);
  ASSERT_TRUE(subtract.ok());
  subtract.value().dragTo(15);
  EXPECT_EQ(doc->selection(), combine(big, small, selection::CombineMode::Subtract));
}

TEST(RegionDrag, ASeedOutsideTheMapOrWithoutANormalIsRefusedAndTheSelectionStays) {
  test::TempDir dir;
  auto doc = openSample(dir);
  ASSERT_TRUE(doc);
  const core::PanoramicMap& m = doc->dataset().maps[0];
  EXPECT_FALSE(RegionDrag::start(*doc, 0, static_cast<std::uint32_t>(m.pixelCount()), selection::Similarity::Colour, selection::CombineMode::Replace).ok());
  EXPECT_FALSE(RegionDrag::start(*doc, doc->dataset().maps.size(), 0, selection::Similarity::Colour,
                                 selection::CombineMode::Replace).ok());
  std::uint32_t invalid = 0;
  while (invalid < m.pixelCount() && m.pointIndex[invalid] >= 0) ++invalid;
  ASSERT_LT(invalid, m.pixelCount()) << "the sample has pixels without a point";
  EXPECT_FALSE(RegionDrag::start(*doc, 0, invalid, selection::Similarity::Normal, selection::CombineMode::Replace).ok());
  // By colour an invalid pixel seeds a region like any other.
  auto colour = RegionDrag::start(*doc, 0, invalid, selection::Similarity::Colour, selection::CombineMode::Replace);
  ASSERT_TRUE(colour.ok());
  colour.value().dragTo(0);
  EXPECT_FALSE(doc->selection().pixels.empty());
}

}  // namespace
}  // namespace pcan::document
