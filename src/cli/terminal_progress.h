#pragma once
// TerminalProgress: a one-line progress bar on stderr for pcannotate. It stays silent when stderr
// is not a terminal, when --quiet was given, and for work that finishes within a second.

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include "core/progress.h"

namespace pcan::cli {

class TerminalProgress final : public core::ProgressSink {
 public:
  explicit TerminalProgress(bool quiet);
  ~TerminalProgress() override;

  void report(double fraction, std::string_view message) override;
  [[nodiscard]] bool isCancelRequested() const override { return false; }
  // Erases the bar (call before printing results).
  void finish();

 private:
  bool m_enabled;
  bool m_drawn = false;
  std::chrono::steady_clock::time_point m_start;
  std::chrono::steady_clock::time_point m_lastDraw;
  std::mutex m_mutex;
};

}  // namespace pcan::cli
