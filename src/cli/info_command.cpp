// pcannotate info FILE... [--json]: what a file holds, without changing anything.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/reading_options.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "core/dataset_summary.h"
#include "io/common/json_writer.h"
#include "document/dataset_loading.h"
#include "io/dataset_io.h"

namespace pcan::cli {

namespace {

using io::jsonNumber;
using io::jsonString;

struct InfoOptions {
  std::vector<std::string> files;
  bool json = false;
  bool quiet = false;
  ReadingOptions reading;
};

std::string summaryJson(const std::string& file, const core::DatasetSummary& s) {
  auto triple = [](const std::array<double, 3>& v) {
    return "[" + jsonNumber(v[0]) + "," + jsonNumber(v[1]) + "," + jsonNumber(v[2]) + "]";
  };
  std::string out = "{\"file\":" + jsonString(file) + ",\"format\":" + jsonString(s.format) +
                    ",\"points\":" + std::to_string(s.points) + ",\"scans\":[";
  for (std::size_t k = 0; k < s.scans.size(); ++k) {
    const auto& scan = s.scans[k];
    out += (k ? "," : "") + std::string("{\"name\":") + jsonString(scan.name) +
           ",\"rows\":" + std::to_string(scan.rows) + ",\"cols\":" + std::to_string(scan.cols) +
           ",\"valid\":" + std::to_string(scan.validPixels) + ",\"invalid\":" + std::to_string(scan.invalidPixels) +
           "}";
  }
  out += "],\"bbox\":{\"min\":" + triple(s.bboxMin) + ",\"max\":" + triple(s.bboxMax) +
         "},\"origin\":" + triple(s.origin) + ",\"properties\":[";
  for (std::size_t k = 0; k < s.properties.size(); ++k) out += (k ? "," : "") + jsonString(s.properties[k]);
  out += "],\"memoryBytes\":" + std::to_string(s.memoryBytes) + ",\"notes\":[";
  for (std::size_t k = 0; k < s.notes.size(); ++k) out += (k ? "," : "") + jsonString(s.notes[k]);
  return out + "]}";
}

void printText(const std::string& file, const core::DatasetSummary& s) {
  std::printf("%s\n", file.c_str());
  std::printf("  format      %s\n", s.format.c_str());
  std::printf("  points      %llu\n", static_cast<unsigned long long>(s.points));
  for (const auto& scan : s.scans) {
    std::printf("  scan        %s: %u rows x %u cols, %llu valid, %llu invalid pixels\n", scan.name.c_str(), scan.rows,
                scan.cols, static_cast<unsigned long long>(scan.validPixels),
                static_cast<unsigned long long>(scan.invalidPixels));
  }
  std::string props;
  for (const auto& p : s.properties) props += (props.empty() ? "" : " ") + p;
  std::printf("  properties  %s\n", props.c_str());
  std::printf("  bbox min    %.4f %.4f %.4f\n", s.bboxMin[0], s.bboxMin[1], s.bboxMin[2]);
  std::printf("  bbox max    %.4f %.4f %.4f\n", s.bboxMax[0], s.bboxMax[1], s.bboxMax[2]);
  if (s.origin != std::array<double, 3>{0, 0, 0}) {
    std::printf("  origin      %.4f %.4f %.4f (positions are stored as float offsets from it)\n", s.origin[0],
                s.origin[1], s.origin[2]);
  }
  std::printf("  memory      %.1f MiB\n", static_cast<double>(s.memoryBytes) / (1024.0 * 1024.0));
  for (const auto& note : s.notes) std::printf("  note        %s\n", note.c_str());
}

int runInfo(const InfoOptions& o) {
  std::vector<std::string> jsonObjects;
  int status = 0;
  // Consecutive PTX files are one dataset only for convert; info describes each file on its own.
  for (const auto& file : o.files) {
    TerminalProgress progress(o.quiet);
    document::LoadOptions load;
    o.reading.applyTo(load);
    load.progress = &progress;
    load.normals = document::NormalsOnLoad::Skip;  // report the file as it is
    auto dataset = document::loadDataset({file}, load);
    progress.finish();
    if (!dataset) {
      status = reportError(dataset.error());
      continue;
    }
    const auto summary = core::summarize(dataset.value());
    if (o.json) {
      jsonObjects.push_back(summaryJson(file, summary));
    } else {
      printText(file, summary);
    }
  }
  if (o.json) {
    if (o.files.size() == 1) {
      if (!jsonObjects.empty()) std::printf("%s\n", jsonObjects[0].c_str());
    } else {
      std::printf("[");
      for (std::size_t k = 0; k < jsonObjects.size(); ++k) std::printf("%s%s", k ? ",\n" : "", jsonObjects[k].c_str());
      std::printf("]\n");
    }
  }
  return status;
}

}  // namespace

void addInfoCommand(CLI::App& app, int& exitCode) {
  auto options = std::make_shared<InfoOptions>();
  auto* cmd =
      app.add_subcommand("info", "Print format, points, scans, properties, bounding box and memory of each file");
  cmd->add_option("files", options->files, "Scans (PLY, PTX, E57, PCD, LAS, PTS, XYZ/TXT/CSV) or PCF files")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", options->json, "One JSON object per file (an array for several)");
  cmd->add_flag("-q,--quiet", options->quiet, "No progress bar");
  addReadingOptions(*cmd, options->reading);
  cmd->callback([options, &exitCode] { exitCode = runInfo(*options); });
}

}  // namespace pcan::cli
