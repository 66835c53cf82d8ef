// pcannotate simulate -o DIR: a furnished room scanned from several viewpoints, written as a real
// PTX set with its ground truth (simulation/, docs/formats.md "Simulation truth").
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "io/common/staged_files.h"
#include "io/ptx/ptx_writer.h"
#include "simulation/room_scene.h"
#include "simulation/scan_simulator.h"
#include "simulation/truth_files.h"

namespace pcan::cli {

namespace {

struct SimulateOptions {
  std::string outputDir;
  std::uint64_t seed = 1;
  int scans = 3;
  simulation::ScanSettings settings;
  bool singleFile = false;
  bool quiet = false;
};

int runSimulate(SimulateOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(o.outputDir, ec);
  if (ec) {
    std::fprintf(stderr, "pcannotate: cannot create %s: %s\n", o.outputDir.c_str(), ec.message().c_str());
    return 1;
  }
  TerminalProgress progress(o.quiet);
  o.settings.seed = o.seed;
  o.settings.progress = &progress;
  const simulation::Scene scene = simulation::makeFurnishedRoom(o.seed);
  const auto poses = simulation::furnishedRoomScanners(o.scans, o.seed);
  auto simulated = simulation::simulateScans(scene, poses, o.settings);
  if (!simulated) return reportError(simulated.error(), &progress);
  const core::Dataset& dataset = simulated.value().dataset;

  std::vector<simulation::TruthScan> files;
  for (int k = 0; k < o.scans; ++k) {
    simulation::TruthScan f;
    f.ptxFile = o.singleFile ? "scans.ptx" : "scan_" + std::to_string(k) + ".ptx";
    f.scanInFile = o.singleFile ? static_cast<std::uint32_t>(k) : 0;
    f.truthFile = "scan_" + std::to_string(k) + ".truth";
    files.push_back(f);
  }
  const fs::path dir(o.outputDir);
  // Every file is staged and the set replaces an earlier run's whole, so the truth always matches
  // the scans beside it, even after Ctrl-C.
  io::StagedFileSet staged;
  const auto stage = [&](const std::string& name) { return staged.stage((dir / name).string()); };
  const auto failed = [&](const core::Status& s, const std::string& name) {
    core::Error e = s.error();
    e.path = (dir / name).string();
    return reportError(e, &progress);
  };
  for (int k = 0; k < o.scans; ++k) {
    if (o.singleFile && k > 0) break;
    io::PtxWriteOptions write;
    if (!o.singleFile) write.maps = {static_cast<std::size_t>(k)};
    write.progress = &progress;
    const std::string& name = files[static_cast<std::size_t>(k)].ptxFile;
    if (auto s = io::writePtx(stage(name), dataset, write); !s) return failed(s, name);
  }
  for (int k = 0; k < o.scans; ++k) {
    const auto& f = files[static_cast<std::size_t>(k)];
    if (auto s = simulation::writePixelTruth(stage(f.truthFile),
                                             simulated.value().pixelInstances[static_cast<std::size_t>(k)]);
        !s) {
      return failed(s, f.truthFile);
    }
  }
  const simulation::Truth truth = simulation::describeTruth(scene, poses, o.settings, files);
  if (auto s = simulation::writeTruthJson(stage("truth.json"), truth); !s) return failed(s, "truth.json");
  if (auto s = staged.commit(); !s) return reportError(s.error(), &progress);
  progress.finish();
  if (!o.quiet) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::uint64_t pixels = std::uint64_t{o.settings.rows} * o.settings.cols * static_cast<std::uint64_t>(o.scans);
    std::fprintf(stderr, "wrote %s: %d scans of %u x %u, %zu points (%llu invalid pixels), %zu instances, %.2f s\n",
                 o.outputDir.c_str(), o.scans, o.settings.rows, o.settings.cols, dataset.cloud.pointCount(),
                 static_cast<unsigned long long>(pixels - dataset.cloud.pointCount()), truth.instances.size(), seconds);
  }
  return 0;
}

}  // namespace

void addSimulateCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate", "Scan a simulated furnished room from several viewpoints: PTX files plus ground truth");
  cmd->add_option("-o,--output", o->outputDir, "Folder for the PTX files, truth.json and scan_<k>.truth")->required();
  cmd->add_option("--seed", o->seed, "Seed for furniture jitter, scanner placement and noise (default 1)")
      ->check(wholeNumberUpTo(18446744073709551615u));
  cmd->add_option("--scans", o->scans, "Number of scanner positions (default 3)")->check(CLI::Range(1, 64));
  cmd->add_option("--rows", o->settings.rows, "Rows per scan: elevation steps (default 1000)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--cols", o->settings.cols, "Columns per scan: azimuth steps (default 2000)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--noise", o->settings.rangeNoiseM, "Range noise standard deviation, metres (default 0.003)")
      ->check(finiteBetween(0, 0.5));
  cmd->add_option("--max-range", o->settings.maxRangeM, "Maximum range, metres (default 30)")
      ->check(finiteAbove(0));
  cmd->add_flag("--single-file", o->singleFile, "All scans in one scans.ptx instead of scan_<k>.ptx each");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress bar or summary");
  cmd->callback([o, &exitCode] { exitCode = runSimulate(*o); });
}

}  // namespace pcan::cli
