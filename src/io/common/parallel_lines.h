#pragma once
// parseLinesInParallel: runs a line parser over the non-blank lines [first, last) of an indexed
// text (text_scan.h), both cores at once, with progress, cancellation and a deterministic error:
// the failure of the earliest chunk is returned, whatever the threads' timing.

#include <atomic>
#include <optional>
#include <string_view>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/progress.h"
#include "io/common/text_scan.h"

namespace pcan::io {

// parseLine(ordinal, lineBegin, lineEnd) -> core::Status, called once per line, lines of one chunk
// in order. Returns the first error, or Cancelled (naming `path`) when the sink asked for it.
template <typename ParseLine>
core::Status parseLinesInParallel(const std::vector<LineChunk>& chunks, std::uint64_t first, std::uint64_t last,
                                  core::ProgressSink* progress, std::string_view stage, const std::string& path,
                                  ParseLine&& parseLine) {
  std::vector<std::optional<core::Error>> errors(chunks.size());
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t k) {
    const LineChunk& chunk = chunks[k];
    if (cancelled.load(std::memory_order_relaxed)) return;
    if (chunk.firstLine >= last || chunk.firstLine + chunk.lineCount <= first) return;
    forEachLine(chunk, [&](std::uint64_t ordinal, const char* b, const char* e) {
      if (ordinal < first) return true;
      if (ordinal >= last) return false;
      core::Status s = parseLine(ordinal, b, e);
      if (!s) errors[k] = s.error();
      return s.ok();
    });
    const std::size_t finished = done.fetch_add(1) + 1;
    if (progress && finished % 8 == 0) {
      core::reportProgress(progress, static_cast<double>(finished) / static_cast<double>(chunks.size()), stage);
      if (core::cancelRequested(progress)) cancelled = true;
    }
  });
  if (cancelled) return core::makeError(core::ErrorCode::Cancelled, "cancelled", path);
  for (auto& e : errors) {
    if (e) return *e;
  }
  return {};
}

}  // namespace pcan::io
