#include "document/plane_detection_job.h"

#include <chrono>
#include <vector>

namespace pcan::document {

PlaneDetectionJob::PlaneDetectionJob(const Document& document, segmentation::SegmentScope scope,
                                     segmentation::PlaneDetectionOptions options)
    : m_dataset(document.sharedDataset()) {
  std::vector<std::uint32_t> points = segmentation::pointsInScope(document.annotation(), scope);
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
  return m_result.valid() && m_result.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

core::Result<segmentation::PlaneGroups> PlaneDetectionJob::apply(Document& document) {
  if (!m_result.valid()) return core::makeError(core::ErrorCode::InvalidArgument, "the plane detection was applied already");
  core::Result<segmentation::PlaneDetection> detected = m_result.get();
  if (!detected) return detected.error();
  return segmentation::addPlaneGroups(document.annotation(), detected.value());
}

}  // namespace pcan::document
