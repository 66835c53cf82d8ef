// pcannotate convert INPUT... -o OUTPUT: any scan format read (PLY, PTX, E57, PCD, LAS, PTS, XYZ) to PLY or a packet.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/reading_options.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "document/dataset_loading.h"
#include "io/dataset_io.h"

namespace pcan::cli {

namespace {

struct ConvertOptions {
  std::vector<std::string> inputs;
  std::string output;
  std::string to;
  bool ascii = false;
  bool quiet = false;
  ReadingOptions reading;
  bool normals = false;
};

int runConvert(const ConvertOptions& o) {
  io::SaveOptions save;
  save.ascii = o.ascii;
  if (!o.to.empty()) {
    auto f = io::formatFromName(o.to);
    if (!f) {
      return reportError(f.error());
    }
    save.format = f.value();
  } else if (auto f = io::formatFromPath(o.output); !f) {
    std::fprintf(stderr, "pcannotate: %s (or give --to)\n", f.error().describe().c_str());
    return 1;
  } else {
    save.format = f.value();
  }
  const io::OutputRule rule = save.format == io::FileFormat::Pcf   ? io::OutputRule{"a packet", "pcf"}
                              : save.format == io::FileFormat::Pcd ? io::OutputRule{"PCD", "pcd"}
                              : save.format == io::FileFormat::Las ? io::OutputRule{"LAS", "las"}
                                                                   : io::OutputRule{"PLY", "ply"};
  if (int refused = refuseBadOutput(o.output, o.inputs, rule)) {
    return refused;
  }
  TerminalProgress progress(o.quiet);
  document::LoadOptions load;
  o.reading.applyTo(load);
  load.progress = &progress;
  // A conversion keeps what the file holds unless asked to add normals.
  load.normals = o.normals ? document::NormalsOnLoad::WhenMissing : document::NormalsOnLoad::Skip;
  auto dataset = document::loadDataset(o.inputs, load);
  if (!dataset) {
    return reportError(dataset.error(), &progress);
  }
  save.progress = &progress;
  auto status = io::saveDataset(o.output, dataset.value(), save);
  progress.finish();
  if (!status) {
    return reportError(status.error());
  }
  for (const auto& note : dataset.value().notes) std::fprintf(stderr, "pcannotate: note: %s\n", note.c_str());
  if (!o.quiet) {
    std::fprintf(stderr, "wrote %s: %zu points, %zu maps\n", o.output.c_str(), dataset.value().cloud.pointCount(),
                 dataset.value().maps.size());
  }
  return 0;
}

}  // namespace

void addConvertCommand(CLI::App& app, int& exitCode) {
  auto options = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand("convert", "Convert any scan or packet to PLY, PCD (binary), LAS 1.4 or the project packet (PCF + PMFs)");
  cmd->add_option("inputs", options->inputs, "Input files (several PTX files make one dataset)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", options->output, "Output file: .ply, or .pcf (its PMFs are written beside it)")
      ->required();
  cmd->add_option("--to", options->to, "Output format when the extension does not tell: ply or pcf");
  cmd->add_flag("--ascii", options->ascii, "Write ascii PLY instead of binary little endian");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress bar or summary");
  cmd->add_flag("--normals", options->normals, "Estimate normals when the input has none (as `normals` does)");
  addReadingOptions(*cmd, options->reading);
  cmd->callback([options, &exitCode] { exitCode = runConvert(*options); });
}

}  // namespace pcan::cli
