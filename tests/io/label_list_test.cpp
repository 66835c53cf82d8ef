#include "io/annotation/label_list.h"

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace pcan::io {
namespace {

TEST(LabelList, ReadsTextWithColoursHotkeysAndQuotedNames) {
  auto l = readLabelList(test::testData("valid/labels_room.txt"));
  ASSERT_TRUE(l.ok()) << l.error().describe();
  ASSERT_EQ(l.value().size(), 5u);
  EXPECT_EQ(l.value()[0], (LabelEntry{"wall", core::Rgb8{200, 200, 190}, 'w'}));
  EXPECT_EQ(l.value()[2].name, "dining table");
  EXPECT_EQ(l.value()[3], (LabelEntry{"chair", std::nullopt, std::nullopt}));
  EXPECT_EQ(l.value()[4].colour, (core::Rgb8{230, 200, 60}));
}

TEST(LabelList, ReadsJson) {
  auto l = readLabelList(test::testData("valid/labels_room.json"));
  ASSERT_TRUE(l.ok()) << l.error().describe();
  ASSERT_EQ(l.value().size(), 3u);
  EXPECT_EQ(l.value()[0], (LabelEntry{"wall", core::Rgb8{200, 200, 190}, 'w'}));
  EXPECT_EQ(l.value()[2], (LabelEntry{"chair", std::nullopt, 'c'}));
  const std::string bare = R"([{"name": "a"}, {"name": "b", "colour": [1, 2, 3]}])";
  EXPECT_EQ(parseLabelList(bare, "x.json").value().size(), 2u);
}

TEST(LabelList, NamesTheFileAndLineOfWhatIsWrong) {
  const std::string path = test::testData("invalid/labels_hotkey_twice.txt");
  auto twice = readLabelList(path);
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.error().describe().find(path + ": hotkey w is used twice"), std::string::npos)
      << twice.error().describe();
  auto extra = parseLabelList("wall\nfloor #12345 f\n", "l.txt");
  ASSERT_FALSE(extra.ok());
  EXPECT_EQ(extra.error().describe(), "l.txt:2: expected NAME [#RRGGBB] [KEY], found '#12345'");
  EXPECT_FALSE(parseLabelList("\"open\n", "q.txt").ok());
  EXPECT_FALSE(parseLabelList("a\na\n", "d.txt").ok());
  auto json = parseLabelList(R"([{"name": "a", "colour": [1, 2, 300]}])", "c.json");
  ASSERT_FALSE(json.ok());
  EXPECT_NE(json.error().message.find("label 1: colour values"), std::string::npos);
  EXPECT_FALSE(parseLabelList("{\"names\": []}", "n.json").ok());
}

}  // namespace
}  // namespace pcan::io
