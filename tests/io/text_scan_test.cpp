#include "io/common/text_scan.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <random>
#include <string>

namespace pcan::io {
namespace {

template <typename T>
void expectSameAsFromChars(const std::string& text) {
  T fast{}, reference{};
  const char* end = text.data() + text.size();
  const char* q = parseNumber(text.data(), end, fast);
  const char* start = text.data() + (text[0] == '+' ? 1 : 0);
  auto [next, ec] = std::from_chars(start, end, reference);
  ASSERT_EQ(q != nullptr, ec == std::errc() && next == end) << text;
  if (q) {
    EXPECT_EQ(std::memcmp(&fast, &reference, sizeof(T)), 0) << text << " " << fast << " vs " << reference;
  }
}

// The fast decimal path must give bit for bit what std::from_chars gives (seeded, 200 000 cases).
TEST(TextScan, FastDecimalPathEqualsFromChars) {
  std::mt19937_64 rng(20261214);
  std::uniform_int_distribution<int> digits(0, 12), sign(0, 3);
  std::uniform_int_distribution<int> digit(0, 9);
  for (int n = 0; n < 200000; ++n) {
    std::string text;
    const int s = sign(rng);
    if (s == 0) text += '-';
    if (s == 1) text += '+';
    const int whole = digits(rng), fraction = digits(rng);
    for (int i = 0; i < whole; ++i) text += static_cast<char>('0' + digit(rng));
    if (fraction > 0 || whole == 0) text += '.';
    for (int i = 0; i < fraction; ++i) text += static_cast<char>('0' + digit(rng));
    if (text == "." || text == "-." || text == "+.") text += '5';
    expectSameAsFromChars<float>(text);
    expectSameAsFromChars<double>(text);
  }
}

TEST(TextScan, NumbersTheFastPathLeavesToFromChars) {
  for (const char* text : {"1e5", "-2.5E-3", "inf", "-nan", "12345678901234567890123", "0.1234567890123456789"}) {
    expectSameAsFromChars<float>(text);
    expectSameAsFromChars<double>(text);
  }
}

TEST(TextScan, RejectsNumbersRunningIntoLetters) {
  double v = 0;
  const std::string text = "1.5abc";
  EXPECT_EQ(parseNumber(text.data(), text.data() + text.size(), v), nullptr);
}

TEST(TextScan, IndexesNonBlankLinesAcrossChunks) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += (i % 7 == 0 ? "  \r\n" : std::to_string(i) + " 1 2\n");
  const auto chunks = indexLines(text.data(), text.data() + text.size(), 16);
  ASSERT_GT(chunks.size(), 1u);
  const std::uint64_t total = chunks.back().firstLine + chunks.back().lineCount;
  EXPECT_EQ(total, 5000u - 715u);  // every 7th of 5000 lines is blank
  const char* line = findLine(chunks, 1);  // second non-blank line is "2 1 2"
  ASSERT_NE(line, nullptr);
  EXPECT_EQ(std::string(line, 5), "2 1 2");
}

}  // namespace
}  // namespace pcan::io
