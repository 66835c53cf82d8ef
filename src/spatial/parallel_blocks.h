#pragma once
// Runs fn(begin, end) over [0, n) in blocks on all cores, reporting progress as blocks finish and
// stopping early when the sink asks to cancel. Returns false when cancelled.

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <string_view>

#include "core/progress.h"

namespace pcan::spatial {

template <typename Fn>
bool forEachBlock(std::size_t n, std::size_t blockSize, core::ProgressSink* progress, std::string_view message,
                  double progressBegin, double progressEnd, Fn&& fn) {
  const std::size_t blocks = (n + blockSize - 1) / blockSize;
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    if (cancelled.load(std::memory_order_relaxed)) return;
    fn(b * blockSize, std::min(n, (b + 1) * blockSize));
    const std::size_t finished = done.fetch_add(1) + 1;
    if (progress && finished % 16 == 0) {
      const double f = static_cast<double>(finished) / static_cast<double>(blocks);
      core::reportProgress(progress, progressBegin + f * (progressEnd - progressBegin), message);
      if (core::cancelRequested(progress)) cancelled = true;
    }
  });
  return !cancelled;
}

}  // namespace pcan::spatial
