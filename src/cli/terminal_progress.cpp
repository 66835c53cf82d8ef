#include "cli/terminal_progress.h"

#include <unistd.h>

#include <cstdio>

namespace pcan::cli {

TerminalProgress::TerminalProgress(bool quiet)
    : m_enabled(!quiet && ::isatty(STDERR_FILENO)), m_start(std::chrono::steady_clock::now()) {}

TerminalProgress::~TerminalProgress() {
  finish();
}

void TerminalProgress::report(double fraction, std::string_view message) {
  if (!m_enabled) return;
  std::lock_guard lock(m_mutex);
  const auto now = std::chrono::steady_clock::now();
  if (now - m_start < std::chrono::seconds(1)) return;  // short work: no bar at all
  if (m_drawn && now - m_lastDraw < std::chrono::milliseconds(100)) return;
  m_lastDraw = now;
  m_drawn = true;
  constexpr int kWidth = 30;
  const double f = fraction < 0 ? 0 : (fraction > 1 ? 1 : fraction);
  const int filled = static_cast<int>(f * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r[%s] %3d%% %.*s\x1b[K", bar.c_str(), static_cast<int>(f * 100),
               static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
}

void TerminalProgress::finish() {
  std::lock_guard lock(m_mutex);
  if (m_drawn) {
    std::fprintf(stderr, "\r\x1b[K");
    std::fflush(stderr);
    m_drawn = false;
  }
}

}  // namespace pcan::cli
