// pcannotate normals IN... -o OUT.ply and pcannotate ptx2ply OUT.ply IN.ptx...: estimate oriented
// normals (spatial/normal_estimation.h) and write a PLY with normals and curvature.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/number_lists.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "document/dataset_loading.h"
#include "io/dataset_io.h"
#include "spatial/normal_estimation.h"

namespace pcan::cli {

namespace {

struct NormalsCommandOptions {
  std::vector<std::string> inputs;
  std::string output;
  int k = 16;
  double radius = 0;      // > 0: radius neighbourhoods
  double minRadius = -1;  // < 0: automatic
  std::string viewpoint;  // "x,y,z"
  bool recompute = false;
  bool ascii = false;
  bool quiet = false;
};

int runNormals(const NormalsCommandOptions& o) {
  if (int refused = refuseBadOutput(o.output, o.inputs, {"PLY", "ply"})) return refused;
  document::LoadOptions load;
  load.normals = o.recompute ? document::NormalsOnLoad::Recompute : document::NormalsOnLoad::WhenMissing;
  spatial::NormalOptions& normals = load.normalOptions;
  normals.neighbourCount = o.k;
  if (o.radius > 0) normals.radius = o.radius;
  if (o.minRadius >= 0) normals.minimumRadius = o.minRadius;
  if (!o.viewpoint.empty()) {
    Eigen::Vector3d v;
    if (!parsePoint(o.viewpoint, v)) {
      std::fprintf(stderr, "pcannotate: --viewpoint '%s' is not X,Y,Z\n", o.viewpoint.c_str());
      return 2;
    }
    normals.viewpoint = v;
  }
  TerminalProgress progress(o.quiet);
  load.progress = &progress;
  auto dataset = document::loadDataset(o.inputs, load);
  if (!dataset) {
    return reportError(dataset.error(), &progress);
  }
  auto& d = dataset.value();
  io::SaveOptions save;
  save.format = io::FileFormat::Ply;
  save.ascii = o.ascii;
  save.progress = &progress;
  auto s = io::saveDataset(o.output, d, save);
  progress.finish();
  if (!s) {
    return reportError(s.error());
  }
  if (!o.quiet) {
    for (const auto& note : d.notes) std::fprintf(stderr, "pcannotate: note: %s\n", note.c_str());
    std::fprintf(stderr, "wrote %s: %zu points with normals\n", o.output.c_str(), d.cloud.pointCount());
  }
  return 0;
}

void addCommonOptions(CLI::App* cmd, NormalsCommandOptions& o) {
  cmd->add_option("-k,--neighbours", o.k, "Neighbours per normal (PCA), default 16")->check(CLI::Range(3, 1000));
  cmd->add_option("--radius", o.radius, "Every point within this radius (metres) instead of the k nearest")
      ->check(finiteAbove(0));
  cmd->add_option("--min-radius", o.minRadius,
                  "Smallest neighbourhood radius, metres (default: 8x the noise estimated from the data; 0: none)")
      ->check(finiteAbove(0, true));
  cmd->add_flag("--ascii", o.ascii, "Write ascii PLY");
  cmd->add_flag("-q,--quiet", o.quiet, "No progress bar or summary");
}

}  // namespace

void addNormalsCommands(CLI::App& app, int& exitCode) {
  auto normals = std::make_shared<NormalsCommandOptions>();
  auto* cmd = app.add_subcommand("normals", "Estimate oriented normals and curvature, write a PLY");
  cmd->add_option("inputs", normals->inputs, "A scan (PLY, PTX: several make one dataset, E57, PCD, LAS, PTS, XYZ) or a PCF")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", normals->output, "Output PLY")->required();
  cmd->add_option("--viewpoint", normals->viewpoint,
                  "X,Y,Z to orient normals toward (clouds without scanners; default: propagation)");
  cmd->add_flag("--recompute", normals->recompute, "Replace normals the input already has");
  addCommonOptions(cmd, *normals);
  cmd->callback([normals, &exitCode] { exitCode = runNormals(*normals); });

  auto ptx = std::make_shared<NormalsCommandOptions>();
  auto* ptx2ply =
      app.add_subcommand("ptx2ply", "Registered PTX scans to one PLY with oriented normals, colours, intensity");
  ptx2ply->add_option("output", ptx->output, "Output PLY")->required();
  ptx2ply->add_option("inputs", ptx->inputs, "PTX files")->required()->check(CLI::ExistingFile);
  addCommonOptions(ptx2ply, *ptx);
  ptx2ply->callback([ptx, &exitCode] { exitCode = runNormals(*ptx); });
}

}  // namespace pcan::cli
