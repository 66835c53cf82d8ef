#include "document/plane_detection_job.h"

#include <chrono>
#include <vector>

namespace pcan::document {

namespace {

core::Error appliedAlready() {
  return core::makeError(core::ErrorCode::InvalidArgument, "the plane detection was applied already");
}

}  // namespace

PlaneDetectionJob::PlaneDetectionJob(const Document& document, segmentation::SegmentScope scope,
                                     segmentation::PlaneDetectionOptions options)
    : m_dataset(document.sharedDataset()) {
  core::Array<std::uint32_t> points = segmentation::pointsInScope(document.annotation(), scope);
  m_result = std::async(std::launch::async, [this, points = std::move(points), options]() {
    if (points.empty()) {
      return core::Result<segmentation::PlaneDetection>(
          core::makeError(core::ErrorCode::InvalidArgument, "plane detection: no points in scope"));
    }
    return segmentation::detectPlanes(m_dataset->cloud, points, options, &m_progress);
  });
}

PlaneDetectionJob::~PlaneDetectionJob() {
  cancel();
  if (m_result.valid()) m_result.wait();
}

bool PlaneDetectionJob::ready() const {
  return m_detected.has_value() ||
         (m_result.valid() && m_result.wait_for(std::chrono::seconds(0)) == std::future_status::ready);
}

core::Result<segmentation::PlaneGroups> PlaneDetectionJob::apply(Document& document) {
  auto planned = plan(document);
  if (!planned) return planned.error();
  return commit(document, std::move(planned).value());
}

core::Result<segmentation::PlannedPlaneGroups> PlaneDetectionJob::plan(const Document& document) {
  if (m_committed) return appliedAlready();
  if (!m_detected) m_detected = m_result.get();
  if (!*m_detected) return m_detected->error();
  auto planned = segmentation::planPlaneGroups(document.annotation(), m_detected->value());
  if (planned) m_record = io::JournalWriter::encodeRecord(planned.value().change);
  return planned;
}

core::Result<segmentation::PlaneGroups> PlaneDetectionJob::commit(Document& document,
                                                                  segmentation::PlannedPlaneGroups planned) {
  if (m_committed) return appliedAlready();
  if (planned.plannedAt != document.annotation().changeCount()) {
    auto again = plan(document);
    if (!again) return again.error();
    planned = std::move(again).value();
  }
  const std::string description = planned.change.description;
  document.journalNextChangeAs(description, std::move(m_record));
  auto made = segmentation::commitPlaneGroups(document.annotation(), std::move(planned));
  document.forgetPreparedRecord();
  m_committed = made.ok();
  return made;
}

}  // namespace pcan::document
