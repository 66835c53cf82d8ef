// The camera file and the point id list that `pcannotate select` reads.
#include <gtest/gtest.h>

#include <string>

#include "io/selection/camera_file.h"
#include "io/selection/id_list.h"
#include "support/test_support.h"

namespace pcan::io {
namespace {

TEST(CameraFile, ReadsTheFormatPagesExample) {
  auto c = readCameraFile(test::testData("valid/camera_looking_down.json"));
  ASSERT_TRUE(c.ok()) << c.error().describe();
  EXPECT_EQ(c.value().width, 100);
  EXPECT_EQ(c.value().height, 100);
  EXPECT_EQ(c.value().view(2, 3), -10.0);  // rows as written
  EXPECT_EQ(c.value().projection(3, 2), -1.0);
}

TEST(CameraFile, TruncatedFileNamesTheFileAndByte) {
  const std::string path = test::testData("invalid/camera_truncated.json");
  auto c = readCameraFile(path);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().describe().find(path + "@byte"), std::string::npos) << c.error().describe();
}

TEST(CameraFile, WrongMembersAreNamed) {
  const std::string view = "\"view\": [[1,0,0,0],[0,1,0,0],[0,0,1,-10],[0,0,0,1]]";
  const std::string projection = "\"projection\": [[1,0,0,0],[0,1,0,0],[0,0,-1,-0.2],[0,0,-1,0]]";
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"[1, 2]", "a camera file is a JSON object"},
      {"{\"view\": [[1,0,0,0]], " + projection + ", \"width\": 10, \"height\": 10}", "'view' must be four rows"},
      {"{" + view + ", \"width\": 10, \"height\": 10}", "'projection' must be four rows"},
      {"{" + view + ", " + projection + ", \"width\": 10.5, \"height\": 10}", "'width' and 'height'"},
      {"{" + view + ", " + projection + ", \"width\": 0, \"height\": 10}", "'width' and 'height'"},
      {"{\"view\": [[0,0,0,0],[0,0,0,0],[0,0,0,0],[0,0,0,0]], " + projection + ", \"width\": 10, \"height\": 10}",
       "singular"},
  };
  for (const Case& c : cases) {
    auto r = parseCameraJson(c.text, "cam.json");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.error().describe().find("cam.json"), std::string::npos) << r.error().describe();
    EXPECT_NE(r.error().describe().find(c.expected), std::string::npos) << r.error().describe();
  }
}

TEST(IdList, SortsDropsDuplicatesAndSkipsBlankLines) {
  auto ids = readIdList(test::testData("valid/ids_crlf_blank_duplicate.txt"));
  ASSERT_TRUE(ids.ok()) << ids.error().describe();
  EXPECT_EQ(ids.value(), (std::vector<std::uint32_t>{0, 3, 17}));
  auto none = parseIdList("", "empty.txt");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none.value().empty());
}

TEST(IdList, BadLinesAreNamedByLine) {
  const std::string path = test::testData("invalid/ids_negative.txt");
  auto ids = readIdList(path);
  ASSERT_FALSE(ids.ok());
  EXPECT_EQ(ids.error().describe(), path + ":3: '-4' is not a point id");
  EXPECT_FALSE(parseIdList("5000000000\n", "big.txt").ok());  // beyond 32 bits
  EXPECT_FALSE(parseIdList("7 \n", "space.txt").ok());
  EXPECT_FALSE(readIdList(test::testData("no/such/file.txt")).ok());
}

}  // namespace
}  // namespace pcan::io
