#pragma once
// The annotation in the forms ML pipelines read (issue 5; docs/formats.md, "Label exports"), each
// from an ExportPlan (annotation/export_plan.h) and each written atomically:
// - a PLY of the points with uint32 `label` and `instance` properties (the cloud's own properties
//   kept: with `scan`, `row`, `col` for points from panoramic maps, so labels map back to pixels);
// - the JSON label map that goes with it: label and instance ids to names, groups and primitives;
// - SemanticKITTI `.label`: one uint32 per point, the label in the low 16 bits, the instance in
//   the high 16;
// - a summary table, CSV or JSON: one row per instance (label, points, primitive).

#include <string>
#include <vector>

#include "annotation/annotation.h"
#include "annotation/export_plan.h"
#include "core/dataset.h"
#include "core/error.h"

namespace pcan::io {

[[nodiscard]] core::Status writeLabelledPly(const std::string& path, const core::Dataset& dataset,
                                            const annotation::Annotation& annotation,
                                            const annotation::ExportPlan& plan, bool ascii = false);
// A binary PCD of the points with uint32 `label` and `object` (the instance) fields, as PCL's
// labelled point types read them.
[[nodiscard]] core::Status writeLabelledPcd(const std::string& path, const core::Dataset& dataset,
                                            const annotation::Annotation& annotation,
                                            const annotation::ExportPlan& plan);
// A LAS 1.4 of the points, each label's class in the classification field (its ASPRS class where
// its name is one, "ground" 2, "building" 6 ..., the others from 64; points in no group 1,
// unclassified), the table in the classification lookup VLR and beside it as OUT.classes.csv,
// and the group id as an extra-bytes field `group`.
[[nodiscard]] core::Status writeLabelledLas(const std::string& path, const core::Dataset& dataset,
                                            const annotation::Annotation& annotation,
                                            const annotation::ExportPlan& plan);
// The class table beside a LAS export: OUT with its extension replaced by ".classes.csv".
[[nodiscard]] std::string lasClassTablePath(const std::string& lasPath);
[[nodiscard]] core::Status writeLabelMap(const std::string& path, const annotation::ExportPlan& plan);
// Refuses more than 65 535 labels or instances (they would not fit 16 bits).
[[nodiscard]] core::Status writeSemanticKitti(const std::string& path, const annotation::Annotation& annotation,
                                              const annotation::ExportPlan& plan);
[[nodiscard]] core::Status writeSummaryCsv(const std::string& path, const annotation::ExportPlan& plan);
[[nodiscard]] core::Status writeSummaryJson(const std::string& path, const annotation::ExportPlan& plan);

// The label map written beside a PLY export: OUT with its extension replaced by ".labels.json"
// ("room.ply" -> "room.labels.json").
[[nodiscard]] std::string labelMapPath(const std::string& plyPath);

// Whether `path` may take an export in `format` (io/common/output_check.h): not one of `inputs`
// or their packets' files, an extension that names that format, a writable folder; for "ply" the
// label map beside it too. An unknown format is an InvalidArgument listing the known ones.
[[nodiscard]] core::Status checkLabelsOutput(const std::string& format, const std::string& path,
                                             const std::vector<std::string>& inputs);

// One of the above by name, as `labels export --format` and an annotate script's `export` line
// take it: "ply" (and its label map beside it, OUT with the extension .labels.json), "pcd", "las"
// (and its class table beside it), "kitti",
// "summary-csv" or "summary-json".
[[nodiscard]] core::Status writeLabels(const std::string& format, const std::string& path,
                                       const core::Dataset& dataset, const annotation::Annotation& annotation,
                                       const annotation::ExportOptions& options, bool ascii = false);

}  // namespace pcan::io
