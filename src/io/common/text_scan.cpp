#include "io/common/text_scan.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

namespace pcan::io {

std::string_view tokenAt(const char* p, const char* end) {
  p = skipBlanks(p, end);
  const char* q = p;
  while (q < end && !isBlankChar(*q) && *q != '\n') ++q;
  return {p, static_cast<std::size_t>(q - p)};
}

std::uint64_t lineNumberAt(const char* begin, const char* at) {
  return 1 + static_cast<std::uint64_t>(std::count(begin, at, '\n'));
}

namespace {
std::uint64_t countNonBlankLines(const char* p, const char* end) {
  std::uint64_t count = 0;
  while (p < end) {
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    const char* lineEnd = nl ? static_cast<const char*>(nl) : end;
    // Most lines start with a digit or '-': the loop only runs for blank-looking starts.
    if (p < lineEnd && !isBlankChar(*p)) {
      ++count;
    } else if (skipBlanks(p, lineEnd) != lineEnd) {
      ++count;
    }
    p = lineEnd + 1;
  }
  return count;
}
}  // namespace

std::vector<LineChunk> indexLines(const char* begin, const char* end, std::size_t chunks) {
  std::vector<LineChunk> out;
  const auto total = static_cast<std::size_t>(end - begin);
  chunks = std::max<std::size_t>(1, std::min(chunks, total / 4096 + 1));
  const char* start = begin;
  for (std::size_t i = 1; i <= chunks && start < end; ++i) {
    const char* cut = (i == chunks) ? end : begin + total * i / chunks;
    if (cut < start) cut = start;
    if (cut < end) {
      const void* nl = std::memchr(cut, '\n', static_cast<std::size_t>(end - cut));
      cut = nl ? static_cast<const char*>(nl) + 1 : end;
    }
    out.push_back({start, cut, 0, 0});
    start = cut;
  }
  tbb::parallel_for(std::size_t{0}, out.size(),
                    [&](std::size_t i) { out[i].lineCount = countNonBlankLines(out[i].begin, out[i].end); });
  std::uint64_t first = 0;
  for (auto& c : out) {
    c.firstLine = first;
    first += c.lineCount;
  }
  return out;
}

const char* findLine(const std::vector<LineChunk>& chunks, std::uint64_t ordinal) {
  for (const auto& c : chunks) {
    if (ordinal >= c.firstLine + c.lineCount) continue;
    const char* found = nullptr;
    forEachLine(c, [&](std::uint64_t n, const char* b, const char*) {
      if (n == ordinal) {
        found = b;
        return false;
      }
      return true;
    });
    return found;
  }
  return nullptr;
}

}  // namespace pcan::io
