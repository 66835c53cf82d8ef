#pragma once
// PlaneDetectionJob: global plane detection as the window runs it (issue 13, threads): on a
// worker, over what does not change while it runs (the document's shared dataset, and the ids of
// the points in scope taken when it starts), with progress and cancel; its result comes back as
// one edit applied on the document's thread, to the annotation as it is then (edits made
// meanwhile stay: points that went into a locked group since are refused, as always).
//
// Not copyable; the destructor cancels and waits for the worker.

#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/progress.h"
#include "document/document.h"
#include "segmentation/plane_detection.h"
#include "segmentation/result_groups.h"

namespace pcan::document {

class PlaneDetectionJob {
 public:
  // Starts at once; the points in `scope` are read now, on the caller's (the document's) thread.
  PlaneDetectionJob(const Document& document, segmentation::SegmentScope scope,
                    segmentation::PlaneDetectionOptions options);
  PlaneDetectionJob(const PlaneDetectionJob&) = delete;
  PlaneDetectionJob& operator=(const PlaneDetectionJob&) = delete;
  ~PlaneDetectionJob();

  // Any thread.
  [[nodiscard]] bool ready() const;
  [[nodiscard]] double progress() const { return m_progress.fraction.load(); }
  void cancel() { m_progress.cancelled = true; }

  // The document's thread, once ready() (waits otherwise): the planes as groups, one undo step.
  // An error when the detection failed or was cancelled (the annotation is then untouched).
  [[nodiscard]] core::Result<segmentation::PlaneGroups> apply(Document& document);

  // apply() in two halves, so that the window's thread does not build a step of millions of
  // points. plan(): once ready() (waits otherwise), on any thread, while nothing edits the
  // document (the window blocks edits meanwhile). commit(): on the document's thread; if the
  // annotation changed after all since the plan, it plans again there.
  [[nodiscard]] core::Result<segmentation::PlannedPlaneGroups> plan(const Document& document);
  [[nodiscard]] core::Result<segmentation::PlaneGroups> commit(Document& document,
                                                               segmentation::PlannedPlaneGroups planned);

 private:
  struct Progress final : core::ProgressSink {
    std::atomic<double> fraction{0};
    std::atomic<bool> cancelled{false};
    void report(double f, std::string_view) override { fraction = f; }
    [[nodiscard]] bool isCancelRequested() const override { return cancelled; }
  };
  Progress m_progress;
  std::shared_ptr<const core::Dataset> m_dataset;  // kept alive while the worker reads it
  std::future<core::Result<segmentation::PlaneDetection>> m_result;
  std::optional<core::Result<segmentation::PlaneDetection>> m_detected;  // taken from m_result
  bool m_committed = false;
  io::ChangeBytes m_record;  // the journal record of the last plan, encoded with it
};

}  // namespace pcan::document
