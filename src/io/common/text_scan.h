#pragma once
// Helpers for the text formats (PLY ascii, PTX): tokens, numbers, and a line index that lets both
// cores parse one file at once.
//
// The trick: a first parallel pass counts the non-blank lines of each byte chunk (memchr speed);
// prefix sums then give every chunk the ordinal of its first line, so a second parallel pass can
// parse each chunk straight into the final arrays at the right index. Blank lines (only spaces,
// tabs, '\r') are skipped by both passes; real file line numbers, needed only for error messages,
// are recomputed on demand by lineNumberAt().

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace pcan::io {

inline bool isBlankChar(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

inline const char* skipBlanks(const char* p, const char* end) {
  while (p < end && isBlankChar(*p)) ++p;
  return p;
}

// Reads one number at p (after blanks); accepts a leading '+'. Returns the position after it, or
// nullptr when the text there is not a number of this type (or overflows it).
template <typename T>
inline const char* parseNumber(const char* p, const char* end, T& out) {
  p = skipBlanks(p, end);
  if (p < end && *p == '+') ++p;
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

}  // namespace pcan::io
