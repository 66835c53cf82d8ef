#include "io/las/las_writer.h"
#include "io/pcd/pcd_writer.h"
#include "io/annotation/label_exports.h"

#include <filesystem>
#include <sstream>

#include "io/common/atomic_file.h"
#include "io/common/json_writer.h"
#include "io/common/output_check.h"
#include "io/ply/ply_writer.h"

namespace pcan::io {

namespace {

core::Status writeText(const std::string& path, const std::string& text) {
  auto out = AtomicFileWriter::create(path);
  if (!out) return out.error();
  if (auto s = out.value().write(text); !s) return s;
  return out.value().commit();
}

std::string primitiveJson(const std::optional<core::Primitive>& p) {
  if (!p) return "null";
  std::ostringstream s;
  s << "{\"type\":" << jsonString(core::primitiveTypeName(p->type)) << ",\"parameters\":[";
  for (int i = 0; i < core::primitiveParameterCount(p->type); ++i) {
    s << (i ? "," : "") << jsonNumber(p->parameters[static_cast<std::size_t>(i)]);
  }
  s << "]}";
  return s.str();
}

// Two CSV fields: the type, and the parameters separated by spaces (both empty without one).
std::string primitiveCsv(const std::optional<core::Primitive>& p) {
  if (!p) return ",";
  std::ostringstream s;
  s << core::primitiveTypeName(p->type) << ",";
  for (int i = 0; i < core::primitiveParameterCount(p->type); ++i) {
    s << (i ? " " : "") << jsonNumber(p->parameters[static_cast<std::size_t>(i)]);
  }
  return s.str();
}

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::ostringstream s;
  s << '"';
  for (char c : text) s << (c == '"' ? "\"\"" : std::string(1, c));
  s << '"';
  return s.str();
}

std::string joinedGroups(const annotation::ExportedInstance& e, const char* separator) {
  std::ostringstream s;
  for (std::size_t i = 0; i < e.groups.size(); ++i) s << (i ? separator : "") << e.groups[i];
  return s.str();
}

}  // namespace

core::Status writeLabelledPly(const std::string& path, const core::Dataset& dataset,
                              const annotation::Annotation& annotation, const annotation::ExportPlan& plan,
                              bool ascii) {
  if (annotation.pointCount() != dataset.cloud.pointCount()) {
    return core::makeError(core::ErrorCode::CountMismatch, "the annotation is for another dataset", path);
  }
  core::PointCloud cloud = dataset.cloud;
  for (const char* name : {"label", "instance"}) {
    if (cloud.findExtraField(name)) {
      return core::makeError(core::ErrorCode::InvalidArgument,
                             std::string("the cloud already has a property named ") + name, path);
    }
  }
  const auto addField = [&](const char* name, const std::vector<std::uint32_t>& values) {
    core::ExtraField f;
    f.name = name;
    f.sourceType = core::ScalarType::UInt32;
    f.values.resize(values.size());
    std::copy(values.begin(), values.end(), f.values.begin());
    cloud.extraFields.push_back(std::move(f));
  };
  const std::vector<std::uint32_t> instances = plan.pointInstances(annotation);
  addField("label", plan.labelsOf(instances));
  addField("instance", instances);
  PlyWriteOptions options;
  options.ascii = ascii;
  options.comments = {"pcannotate labels: label and instance ids as in the label map; 0 = in no group"};
  return writePly(path, cloud, options);
}

core::Status writeLabelledPcd(const std::string& path, const core::Dataset& dataset,
                              const annotation::Annotation& annotation, const annotation::ExportPlan& plan) {
  if (annotation.pointCount() != dataset.cloud.pointCount()) {
    return core::makeError(core::ErrorCode::CountMismatch, "the annotation is for another dataset", path);
  }
  std::vector<std::uint32_t> instances = plan.pointInstances(annotation);
  std::vector<std::uint32_t> labels = plan.labelsOf(instances);
  PcdWriteOptions options;
  options.uint32Fields = {{"label", std::move(labels)}, {"object", std::move(instances)}};
  return writePcd(path, dataset.cloud, options);
}

core::Status writeLabelledLas(const std::string& path, const core::Dataset& dataset,
                              const annotation::Annotation& annotation, const annotation::ExportPlan& plan) {
  if (annotation.pointCount() != dataset.cloud.pointCount()) {
    return core::makeError(core::ErrorCode::CountMismatch, "the annotation is for another dataset", path);
  }
  // Each label its ASPRS class where its name is one, else the next from 64 (user definable).
  std::vector<std::uint8_t> classOfLabel(plan.labels.size() + 1, 1);  // label 0, in no group: unclassified
  LasWriteOptions options;
  std::uint32_t next = 64;
  for (const annotation::ExportedLabel& l : plan.labels) {
    std::uint8_t cls = standardLasClass(l.name);
    if (cls == 0) {
      if (next > 255) {
        return core::makeError(core::ErrorCode::InvalidArgument,
                               "more than 192 labels without an ASPRS class do not fit LAS classes 64-255", path);
      }
      cls = static_cast<std::uint8_t>(next++);
    }
    classOfLabel[l.id] = cls;
    options.classNames.emplace_back(cls, l.name);
  }
  const std::vector<std::uint32_t> labels = plan.pointLabels(annotation);
  options.classification.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) options.classification[i] = classOfLabel[labels[i]];
  const std::span<const std::uint32_t> groups = annotation.pointGroups();
  options.uint32Fields = {{"group", std::vector<std::uint32_t>(groups.begin(), groups.end())}};
  if (dataset.cloud.findExtraField("group")) {
    return core::makeError(core::ErrorCode::InvalidArgument, "the cloud already has a property named group", path);
  }
  // The cloud's own Classification, if it has one, is replaced by the labels'.
  if (auto s = writeLas(path, dataset.cloud, options); !s) return s;
  std::ostringstream table;
  table << "class,label\n1,(in no group)\n";
  for (const auto& [cls, name] : options.classNames) table << int{cls} << "," << csvField(name) << "\n";
  return writeText(lasClassTablePath(path), table.str());
}

std::string lasClassTablePath(const std::string& lasPath) {
  return std::filesystem::path(lasPath).replace_extension(".classes.csv").string();
}

core::Status writeLabelMap(const std::string& path, const annotation::ExportPlan& plan) {
  std::ostringstream s;
  s << "{\n  \"labels\": [\n    {\"id\": 0, \"name\": \"none\"}";
  for (const annotation::ExportedLabel& l : plan.labels) {
    s << ",\n    {\"id\": " << l.id << ", \"name\": " << jsonString(l.name) << ", \"colour\": [" << int{l.colour.r}
      << ", " << int{l.colour.g} << ", " << int{l.colour.b} << "]}";
  }
  s << "\n  ],\n  \"instances\": [\n    {\"id\": 0, \"label\": 0}";
  for (const annotation::ExportedInstance& e : plan.instances) {
    s << ",\n    {\"id\": " << e.id << ", \"label\": " << e.label << ", \"groups\": [" << joinedGroups(e, ",")
      << "], \"points\": " << e.points << ", \"invalidPixels\": " << e.invalidPixels
      << ", \"primitive\": " << primitiveJson(e.primitive) << "}";
  }
  s << "\n  ]\n}\n";
  return writeText(path, s.str());
}

core::Status writeSemanticKitti(const std::string& path, const annotation::Annotation& annotation,
                                const annotation::ExportPlan& plan) {
  if (plan.labels.size() > 0xFFFF || plan.instances.size() > 0xFFFF) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "SemanticKITTI labels hold at most 65 535 labels and instances", path);
  }
  const std::vector<std::uint32_t> instances = plan.pointInstances(annotation), labels = plan.labelsOf(instances);
  std::vector<std::uint32_t> packed(labels.size());
  for (std::size_t i = 0; i < packed.size(); ++i) packed[i] = labels[i] | (instances[i] << 16);
  auto out = AtomicFileWriter::create(path);
  if (!out) return out.error();
  if (auto s = out.value().write(packed.data(), packed.size() * sizeof(std::uint32_t)); !s) return s;
  return out.value().commit();
}

core::Status writeSummaryCsv(const std::string& path, const annotation::ExportPlan& plan) {
  std::ostringstream s;
  s << "instance,label_id,label,groups,points,invalid_pixels,primitive,parameters\n";
  for (const annotation::ExportedInstance& e : plan.instances) {
    s << e.id << "," << e.label << "," << csvField(plan.labels[e.label - 1].name) << "," << joinedGroups(e, " ") << ","
      << e.points << "," << e.invalidPixels << "," << primitiveCsv(e.primitive) << "\n";
  }
  return writeText(path, s.str());
}

core::Status writeSummaryJson(const std::string& path, const annotation::ExportPlan& plan) {
  std::ostringstream s;
  s << "[";
  for (const annotation::ExportedInstance& e : plan.instances) {
    s << (e.id > 1 ? ",\n " : "\n ") << "{\"instance\": " << e.id << ", \"label\": " << jsonString(plan.labels[e.label - 1].name)
      << ", \"labelId\": " << e.label << ", \"groups\": [" << joinedGroups(e, ",") << "], \"points\": " << e.points
      << ", \"invalidPixels\": " << e.invalidPixels << ", \"primitive\": " << primitiveJson(e.primitive) << "}";
  }
  s << "\n]\n";
  return writeText(path, s.str());
}

core::Status checkLabelsOutput(const std::string& format, const std::string& path,
                               const std::vector<std::string>& inputs) {
  const OutputRule rule = format == "ply"           ? OutputRule{"PLY", "ply"}
                          : format == "kitti"       ? OutputRule{"SemanticKITTI labels", "label"}
                          : format == "summary-csv" ? OutputRule{"CSV", "csv"}
                          : format == "summary-json" ? OutputRule{"JSON", "json"}
                          : format == "pcd"          ? OutputRule{"PCD", "pcd"}
                          : format == "las"          ? OutputRule{"LAS", "las"}
                                                     : OutputRule{};
  if (rule.extension.empty()) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "unknown export format '" + format + "'; known: ply, pcd, las, kitti, summary-csv, summary-json");
  }
  if (auto s = checkOutput(path, inputs, rule); !s) return s;
  if (format == "ply") return checkOutput(labelMapPath(path), inputs, {"JSON", "json"});
  if (format == "las") return checkOutput(lasClassTablePath(path), inputs, {"CSV", "csv"});
  return {};
}

std::string labelMapPath(const std::string& plyPath) {
  return std::filesystem::path(plyPath).replace_extension(".labels.json").string();
}

core::Status writeLabels(const std::string& format, const std::string& path, const core::Dataset& dataset,
                         const annotation::Annotation& annotation, const annotation::ExportOptions& options,
                         bool ascii) {
  const annotation::ExportPlan plan = annotation::planExport(annotation, options);
  if (format == "ply") {
    if (auto s = writeLabelledPly(path, dataset, annotation, plan, ascii); !s) return s;
    return writeLabelMap(labelMapPath(path), plan);
  }
  if (format == "pcd") return writeLabelledPcd(path, dataset, annotation, plan);
  if (format == "las") return writeLabelledLas(path, dataset, annotation, plan);
  if (format == "kitti") return writeSemanticKitti(path, annotation, plan);
  if (format == "summary-csv") return writeSummaryCsv(path, plan);
  if (format == "summary-json") return writeSummaryJson(path, plan);
  return core::makeError(core::ErrorCode::InvalidArgument,
                         "the export format must be ply, pcd, las, kitti, summary-csv or summary-json, not " + format);
}

}  // namespace pcan::io
