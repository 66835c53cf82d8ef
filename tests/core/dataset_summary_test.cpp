#include "core/dataset_summary.h"

#include <gtest/gtest.h>

namespace pcan::core {
namespace {

TEST(DatasetSummary, CountsValidAndInvalidPixelsAndGlobalBounds) {
  Dataset d;
  d.cloud.origin = {1000, 2000, 0};
  d.cloud.positions = {{-1, 0, 0}, {2, 3, 4}};
  d.cloud.scanIndex = {0, 0};
  d.cloud.row = {0, 1};
  d.cloud.col = {0, 0};
  PanoramicMap m;
  m.rows = 2;
  m.cols = 2;
  m.allocatePixels();
  m.pointIndex = {0, kInvalidPoint, 1, kInvalidPoint};
  d.maps.push_back(m);
  const auto s = summarize(d);
  EXPECT_EQ(s.points, 2u);
  ASSERT_EQ(s.scans.size(), 1u);
  EXPECT_EQ(s.scans[0].validPixels, 2u);
  EXPECT_EQ(s.scans[0].invalidPixels, 2u);
  EXPECT_EQ(s.bboxMin, (std::array<double, 3>{999, 2000, 0}));
  EXPECT_EQ(s.bboxMax, (std::array<double, 3>{1002, 2003, 4}));
  EXPECT_EQ(s.properties, (std::vector<std::string>{"x", "y", "z", "scan", "row", "col"}));
}

}  // namespace
}  // namespace pcan::core
