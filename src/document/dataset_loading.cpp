#include "document/dataset_loading.h"

#include <cstdio>

#include "io/dataset_io.h"

namespace pcan::document {

namespace {

std::string describeNormals(const spatial::NormalReport& r, int k) {
  using spatial::NeighbourhoodKind;
  using spatial::OrientationKind;
  std::string text = "estimated normals: ";
  text += r.neighbourhood == NeighbourhoodKind::ScanGrid   ? "scan-grid neighbourhoods"
          : r.neighbourhood == NeighbourhoodKind::KNearest ? "k-d tree neighbourhoods"
                                                           : "radius neighbourhoods";
  text += ", k = " + std::to_string(k);
  char numbers[96];
  std::snprintf(numbers, sizeof numbers, ", noise %.2f mm, at least %.1f mm wide", 1000 * r.noiseEstimateM,
                1000 * r.minimumRadiusM);
  text += numbers;
  text += r.orientation == OrientationKind::TowardScanners    ? ", oriented toward the scanners"
          : r.orientation == OrientationKind::TowardViewpoint ? ", oriented toward the viewpoint"
          : r.orientation == OrientationKind::Propagated
              ? ", oriented by propagation (" + std::to_string(r.components) + " parts, lowest point up)"
              : ", not oriented";
  return text;
}

}  // namespace

core::Status estimateNormalsOnLoad(core::Dataset& dataset, const LoadOptions& options) {
  const bool wanted = options.normals == NormalsOnLoad::Recompute ||
                      (options.normals == NormalsOnLoad::WhenMissing && !dataset.cloud.hasNormals());
  if (!wanted || dataset.cloud.pointCount() == 0) return {};
  spatial::NormalOptions o = options.normalOptions;
  o.progress = options.progress;
  auto report = spatial::estimateNormals(dataset, o);
  if (!report) return report.error();
  dataset.notes.push_back(describeNormals(report.value(), o.neighbourCount));
  if (options.normalReport) *options.normalReport = report.value();
  return {};
}

core::Result<core::Dataset> loadDataset(const std::vector<std::string>& paths, const LoadOptions& options) {
  auto loaded = io::readDataset(paths, {options.dropNonFinite, options.progress, options.columns, options.partial});
  if (!loaded) return loaded;
  if (auto s = estimateNormalsOnLoad(loaded.value(), options); !s) return s.error();
  return loaded;
}

}  // namespace pcan::document
