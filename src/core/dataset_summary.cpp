#include "core/dataset_summary.h"

namespace pcan::core {

DatasetSummary summarize(const Dataset& d) {
  DatasetSummary s;
  const PointCloud& c = d.cloud;
  s.format = d.sourceFormat;
  s.points = c.pointCount();
  for (const auto& m : d.maps) {
    ScanSummary scan;
    scan.name = m.name;
    scan.rows = m.rows;
    scan.cols = m.cols;
    scan.validPixels = m.validPixelCount();
    scan.invalidPixels = m.pixelCount() - scan.validPixels;
    s.scans.push_back(scan);
  }
  s.properties = {"x", "y", "z"};
  if (c.hasNormals()) s.properties.insert(s.properties.end(), {"nx", "ny", "nz"});
  if (c.hasColours()) s.properties.insert(s.properties.end(), {"red", "green", "blue"});
  if (c.hasAlpha()) s.properties.push_back("alpha");
  if (c.hasIntensity()) s.properties.push_back("intensity");
  if (c.hasCurvature()) s.properties.push_back("curvature");
  if (c.hasScanGrid()) s.properties.insert(s.properties.end(), {"scan", "row", "col"});
  for (const auto& f : c.extraFields) s.properties.push_back(f.name);
  const auto [lo, hi] = c.localBounds();
  for (int k = 0; k < 3; ++k) {
    s.bboxMin[static_cast<std::size_t>(k)] = c.origin[k] + static_cast<double>(lo[k]);
    s.bboxMax[static_cast<std::size_t>(k)] = c.origin[k] + static_cast<double>(hi[k]);
    s.origin[static_cast<std::size_t>(k)] = c.origin[k];
  }
  s.memoryBytes = c.memoryBytes();
  for (const auto& m : d.maps) {
    s.memoryBytes += m.colours.capacity() * sizeof(Rgb8) + m.intensity.capacity() * sizeof(float) +
                     m.pointIndex.capacity() * sizeof(std::int32_t);
  }
  s.notes = d.notes;
  return s;
}

}  // namespace pcan::core
