#include "io/common/json_value.h"

#include <gtest/gtest.h>

#include "io/common/json_writer.h"

namespace pcan::io {
namespace {

TEST(JsonValue, ReadsNestedValuesInOrder) {
  auto r =
      parseJson(R"( {"a": [1, -2.5e3, true, null], "b": {"c": "x\"y\u00e9\ud83d\ude00"}, "a2": false} )", "t.json");
  ASSERT_TRUE(r.ok()) << r.error().describe();
  const JsonValue& v = r.value();
  const auto* a = v.find("a")->asArray();
  ASSERT_EQ(a->size(), 4u);
  EXPECT_EQ(*(*a)[0].asNumber(), 1.0);
  EXPECT_EQ(*(*a)[1].asNumber(), -2500.0);
  EXPECT_TRUE(*(*a)[2].asBool());
  EXPECT_TRUE((*a)[3].isNull());
  EXPECT_EQ(*v.find("b")->find("c")->asString(), "x\"y\xC3\xA9\xF0\x9F\x98\x80");
  EXPECT_FALSE(*v.find("a2")->asBool());
  EXPECT_EQ(v.asObject()->front().first, "a");
  EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(JsonValue, ReadsWhatTheWriterWrites) {
  const double values[] = {0.1, -1e-300, 6.02214076e23, 1.0 / 3.0};
  for (double d : values) {
    std::string text = "[";  // appended piece by piece: GCC 12 warns (-Wrestrict) on the chain of +
    text += jsonNumber(d);
    text += ", ";
    text += jsonString("tab\there \x01");
    text += "]";
    auto r = parseJson(text, "w.json");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(*(*r.value().asArray())[0].asNumber(), d);
    EXPECT_EQ(*(*r.value().asArray())[1].asString(), "tab\there \x01");
  }
}

TEST(JsonValue, ErrorsNameTheByteOffset) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"{\"a\" 1}", "bad.json@byte 5: expected ':'"},
      {"[1, 2", "bad.json@byte 5: expected ',' or ']'"},
      {"[1] x", "bad.json@byte 4: unexpected text after the JSON value"},
      {"\"abc", "bad.json@byte 4: unterminated JSON string"},
      {"[1e999]", "bad.json@byte 1: number out of range"},
      {"{1: 2}", "bad.json@byte 1: expected a quoted member name"},
      {"[-]", "bad.json@byte 1: expected a JSON value"},
      {"\"\\ud800x\"", "bad.json@byte 7: unpaired surrogate"},
      {"", "bad.json@byte 0: unexpected end of JSON"},
  };
  for (const Case& c : cases) {
    auto r = parseJson(c.text, "bad.json");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().describe(), c.message) << c.text;
  }
}

TEST(JsonValue, RefusesDeepNestingInsteadOfOverflowingTheStack) {
  const std::string deep(100000, '[');
  auto r = parseJson(deep, "deep.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "JSON nested deeper than 64 levels");
}

}  // namespace
}  // namespace pcan::io
