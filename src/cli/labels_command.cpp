// pcannotate labels export|stats PACKET: the saved annotation of a packet in the forms ML
// pipelines read (io/annotation/label_exports.h, docs/formats.md "Label exports"), and its counts.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "annotation/export_plan.h"
#include "document/dataset_loading.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "io/annotation/label_exports.h"
#include "cli/annotated_input.h"

namespace pcan::cli {

namespace {

struct LabelsOptions {
  std::string packet, format = "ply", output;
  bool ascii = false, keepInstances = false, emptyGroups = false;
};

core::Result<std::unique_ptr<document::Document>> openSaved(const LabelsOptions& o) {
  document::LoadOptions load;
  load.normals = document::NormalsOnLoad::Skip;  // exported as the packet holds it
  auto s = openPacket(o.packet, load);
  if (s && s.value()->recoverable() > 0) {
    std::fprintf(stderr, "pcannotate: note: %s holds %zu unsaved operations, not in this export (annotate --recover)\n",
                 s.value()->journalPath().c_str(), s.value()->recoverable());
  }
  return s;
}

annotation::ExportPlan plan(const document::Document& s, const LabelsOptions& o) {
  annotation::ExportOptions e;
  e.keepInstances = o.keepInstances;
  e.recordEmptyGroups = o.emptyGroups;
  return annotation::planExport(s.annotation(), e);
}

int runExport(const LabelsOptions& o) {
  if (o.format != "ply" && o.format != "pcd" && o.format != "las" && o.format != "kitti" &&
      o.format != "summary-csv" && o.format != "summary-json") {
    std::fprintf(stderr, "pcannotate: --format must be ply, pcd, las, kitti, summary-csv or summary-json\n");
    return 2;
  }
  if (int refused = reportOutputCheck(io::checkLabelsOutput(o.format, o.output, {o.packet}))) return refused;
  auto s = openSaved(o);
  if (!s) return reportError(s.error());
  annotation::ExportOptions e;
  e.keepInstances = o.keepInstances;
  e.recordEmptyGroups = o.emptyGroups;
  if (auto w = io::writeLabels(o.format, o.output, s.value()->dataset(), s.value()->annotation(), e, o.ascii); !w) {
    return reportError(w.error());
  }
  return 0;
}

int runStats(const LabelsOptions& o) {
  auto s = openSaved(o);
  if (!s) return reportError(s.error());
  const annotation::ExportPlan p = plan(*s.value(), o);
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> byLabel;  // instances, points
  std::size_t labelled = 0;
  for (const annotation::ExportedInstance& e : p.instances) {
    ++byLabel[e.label].first;
    byLabel[e.label].second += e.points;
    labelled += e.points;
  }
  std::printf("%-24s %10s %12s\n", "label", "instances", "points");
  for (const auto& [label, counts] : byLabel) {
    std::printf("%-24s %10zu %12zu\n", p.labels[label - 1].name.c_str(), counts.first, counts.second);
  }
  std::printf("%-24s %10s %12zu\n", "(in no group)", "", s.value()->dataset().cloud.pointCount() - labelled);
  return 0;
}

}  // namespace

void addLabelsCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<LabelsOptions>();
  CLI::App* labels = app.add_subcommand("labels", "Export a packet's saved annotation, or count it");
  labels->require_subcommand(1);
  const auto rules = [o](CLI::App* cmd) {
    cmd->add_option("packet", o->packet, "The packet's PCF (its annotation: room.glf + room.slf)")->required();
    cmd->add_flag("--keep-instances", o->keepInstances,
                  "One instance per group (else groups without a primitive merge by label)");
    cmd->add_flag("--empty-groups", o->emptyGroups, "Also list groups with no points");
  };
  CLI::App* out = labels->add_subcommand("export", "Write labels as PLY (+ label map), SemanticKITTI or a summary");
  rules(out);
  out->add_option("--format", o->format, "ply (default; with OUT.labels.json), pcd (label and object fields), las (classes, with OUT.classes.csv), "
                 "kitti, summary-csv or summary-json");
  out->add_option("-o,--output", o->output, "Output file")->required();
  out->add_flag("--ascii", o->ascii, "ply: ascii instead of binary");
  out->callback([o, &exitCode] { exitCode = runExport(*o); });
  CLI::App* stats = labels->add_subcommand("stats", "Instances and points per label");
  rules(stats);
  stats->callback([o, &exitCode] { exitCode = runStats(*o); });
}

}  // namespace pcan::cli
