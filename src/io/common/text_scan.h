#pragma once
// Helpers for the text formats (PLY ascii, PTX): tokens, numbers, and a line index that lets both
// cores parse one file at once.
//
// The trick: a first parallel pass counts the non-blank lines of each byte chunk (memchr speed);
// prefix sums then give every chunk the ordinal of its first line, so a second parallel pass can
// parse each chunk straight into the final arrays at the right index. Blank lines (only spaces,
// tabs, '\r') are skipped by both passes; real file line numbers, needed only for error messages,
// are recomputed on demand by lineNumberAt().

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace pcan::io {

// Calls visit(line, number) for every line of `text` (numbers from 1; the line without its "\n"
// or "\r\n"), in order, until one returns a failure (a Status that is not ok), which it returns.
template <typename Visit>
auto forEachLine(std::string_view text, Visit&& visit) -> decltype(visit(text, std::uint64_t{})) {
  std::uint64_t number = 0;
  while (!text.empty()) {
    ++number;
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, end);
    text.remove_prefix(std::min(text.size(), end + 1));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (auto status = visit(line, number); !status) return status;
  }
  return {};
}

inline bool isBlankChar(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline const char* skipBlanks(const char* p, const char* end) {
  while (p < end && isBlankChar(*p)) ++p;
  return p;
}

// Reads one number at p (after blanks); accepts a leading '+'. Returns the position after it, or
// nullptr when the text there is not a number of this type (or overflows it).
// Plain decimals ("-12.345678", no exponent) with few enough digits that one IEEE division gives
// the correctly rounded value (Clinger's fast path): the same result as from_chars, several times
// faster. Returns nullptr to send anything else to from_chars.
template <typename T>
inline const char* parseSimpleDecimal(const char* p, const char* end, T& out) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* q = p;
  const bool negative = q < end && *q == '-';
  q += negative;
  std::uint64_t mantissa = 0;
  int digits = 0, fraction = 0;
  const char* first = q;
  while (q < end && static_cast<unsigned char>(*q - '0') < 10) {
    mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
    ++digits;
    ++q;
  }
  const bool hasInteger = q > first;
  if (q < end && *q == '.') {
    ++q;
    const char* f = q;
    while (q < end && static_cast<unsigned char>(*q - '0') < 10) {
      mantissa = mantissa * 10 + static_cast<unsigned>(*q - '0');
      ++digits;
      ++q;
    }
    fraction = static_cast<int>(q - f);
    if (!hasInteger && fraction == 0) return nullptr;
  } else if (!hasInteger) {
    return nullptr;
  }
  if (q < end && !isBlankChar(*q) && *q != '\n') return nullptr;  // exponent, letters: from_chars decides
  if (digits > 19) return nullptr;
  if constexpr (std::is_same_v<T, float>) {
    if (mantissa > (std::uint64_t{1} << 24) || fraction > 10) return nullptr;
    float v = static_cast<float>(mantissa) / static_cast<float>(kPow10[fraction]);
    out = negative ? -v : v;
  } else {
    if (mantissa > (std::uint64_t{1} << 53) || fraction > 22) return nullptr;
    double v = static_cast<double>(mantissa) / kPow10[fraction];
    out = negative ? -v : v;
  }
  return q;
}

template <typename T>
inline const char* parseNumber(const char* p, const char* end, T& out) {
  p = skipBlanks(p, end);
  if (p < end && *p == '+') ++p;
  if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) {
    if (const char* q = parseSimpleDecimal(p, end, out)) return q;
  }
  auto [next, ec] = std::from_chars(p, end, out);
  if (ec != std::errc() || next == p) return nullptr;
  // A number must end at a separator, not run into letters ("1.5abc").
  if (next < end && !isBlankChar(*next) && *next != '\n') return nullptr;
  return next;
}

// The token at p (after blanks) up to the next blank or newline, for error messages.
std::string_view tokenAt(const char* p, const char* end);

// The 1-based line number of byte offset `at` in [begin, end): counts '\n' before it.
std::uint64_t lineNumberAt(const char* begin, const char* at);

struct LineChunk {
  const char* begin;        // first byte of the chunk, at a line start
  const char* end;          // one past its last byte, just after a '\n' (or the range end)
  std::uint64_t firstLine;  // ordinal among non-blank lines of the range
  std::uint64_t lineCount;  // non-blank lines in the chunk
};

// Splits [begin, end) into about `chunks` pieces at line boundaries and counts non-blank lines.
std::vector<LineChunk> indexLines(const char* begin, const char* end, std::size_t chunks);

// Calls fn(lineOrdinal, lineBegin, lineEnd) for each non-blank line of the chunk, in order; stops
// early and returns false when fn returns false. lineEnd excludes the '\n'.
template <typename Fn>
bool forEachLine(const LineChunk& chunk, Fn&& fn) {
  std::uint64_t ordinal = chunk.firstLine;
  const char* p = chunk.begin;
  while (p < chunk.end) {
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(chunk.end - p));
    const char* lineEnd = nl ? static_cast<const char*>(nl) : chunk.end;
    if (skipBlanks(p, lineEnd) != lineEnd) {
      if (!fn(ordinal, p, lineEnd)) return false;
      ++ordinal;
    }
    p = lineEnd + 1;
  }
  return true;
}

// The start of the non-blank line with the given ordinal, or nullptr when there are fewer lines.
const char* findLine(const std::vector<LineChunk>& chunks, std::uint64_t ordinal);

// The shortest decimal text that reads back to the same double (error messages, PTX headers).
inline std::string formatShortest(double v) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

}  // namespace pcan::io
