#pragma once
// ProgressSink: how long work (loading, normals, segmentation, export) reports progress and learns
// that the user asked to cancel. A null sink is allowed everywhere: pass nullptr.
//
// Thread safety: report() and isCancelRequested() may be called from any worker thread; an
// implementation must tolerate concurrent calls. A cancelled job returns ErrorCode::Cancelled and
// changes nothing the caller owns.

#include <string_view>

namespace pcan::core {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // fraction in [0, 1]; message names the current stage ("reading vertices").
  virtual void report(double fraction, std::string_view message) = 0;
  [[nodiscard]] virtual bool isCancelRequested() const = 0;
};

// Null-tolerant helpers so callers need not check the pointer each time.
inline void reportProgress(ProgressSink* sink, double fraction, std::string_view message) {
  if (sink) sink->report(fraction, message);
}
inline bool cancelRequested(const ProgressSink* sink) {
  return sink && sink->isCancelRequested();
}

// Maps a job's [0, 1] onto [begin, end] of an outer sink: scan 2 of 4 reports 0.25..0.5.
class ProgressRange final : public ProgressSink {
 public:
  ProgressRange(ProgressSink* outer, double begin, double end) : m_outer(outer), m_begin(begin), m_end(end) {}
  void report(double fraction, std::string_view message) override {
    reportProgress(m_outer, m_begin + fraction * (m_end - m_begin), message);
  }
  [[nodiscard]] bool isCancelRequested() const override { return cancelRequested(m_outer); }

 private:
  ProgressSink* m_outer;
  double m_begin, m_end;
};

}  // namespace pcan::core
