// pcannotate select TOOL [ARGS] IN...: runs a selection tool headlessly (selection/) and prints
// the selected point ids, one per line, ascending; --count prints their number, --json the ids
// and, for panorama tools, the invalid pixels. A point's id is its index among the valid points in
// input order (file order for PLY; for PTX, scan by scan in the file's point order), the id the
// exports use. The tools themselves are in select_tools.h, shared with annotate scripts.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/report.h"
#include "cli/select_tools.h"
#include "cli/terminal_progress.h"
#include "document/dataset_loading.h"
#include "io/dataset_io.h"

namespace pcan::cli {

namespace {

void print(const SelectOptions& o, const ToolSelection& s, const core::PanoramicMap* map) {
  if (o.count) {
    std::printf("%zu\n", s.points.size());
    return;
  }
  if (!o.json) {
    for (std::uint32_t id : s.points) std::printf("%u\n", id);
    return;
  }
  std::string out = "{\"points\":[";
  for (std::size_t i = 0; i < s.points.size(); ++i) out += (i ? "," : "") + std::to_string(s.points[i]);
  out += "]";
  if (map) {
    // [row, col] pairs, row within a PTX column as for --seed
    out += ",\"invalidPixels\":[";
    for (std::size_t i = 0; i < s.invalidPixels.size(); ++i) {
      const std::uint32_t p = s.invalidPixels[i];
      out += (i ? ",[" : "[") + std::to_string(p / map->cols) + "," + std::to_string(p % map->cols) + "]";
    }
    out += "]";
  }
  out += "}\n";
  std::fputs(out.c_str(), stdout);
}

core::Result<core::Dataset> load(const SelectOptions& o, document::NormalsOnLoad normals) {
  TerminalProgress progress(o.quiet);
  document::LoadOptions load;
  load.normals = normals;
  load.progress = &progress;
  auto d = document::loadDataset(o.inputs, load);
  progress.finish();
  return d;
}

int run(const SelectOptions& o, const std::string& tool) {
  const bool normals = toolNeedsNormals(tool, o);
  auto d = load(o, normals ? document::NormalsOnLoad::WhenMissing : document::NormalsOnLoad::Skip);
  if (!d) return reportError(d.error());
  const auto dataset = std::make_shared<const core::Dataset>(std::move(d).value());
  document::IndexCache indexes(dataset);
  auto s = runTool(tool, o, indexes);
  if (!s) {
    if (s.error().message.starts_with("usage: ")) {
      std::fprintf(stderr, "pcannotate: %s\n", s.error().message.substr(7).c_str());
      return 2;
    }
    return reportError(s.error());
  }
  const bool panorama = tool == "region" || tool == "pixel";
  print(o, s.value(), panorama ? &dataset->maps[s.value().map] : nullptr);
  return 0;
}

}  // namespace

void addSelectCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<SelectOptions>();
  CLI::App* select = app.add_subcommand("select", "Run a selection tool and print the selected point ids");
  select->require_subcommand(1);
  addSelectTools(*select, o, true, [o, &exitCode](const std::string& tool) { exitCode = run(*o, tool); });
}

}  // namespace pcan::cli
