// pcannotate select TOOL [ARGS] IN...: runs a selection tool headlessly (selection/) and prints
// the selected point ids, one per line, ascending; --count prints their number, --json the ids
// and, for panorama tools, the invalid pixels. A point's id is its index among the valid points in
// input order (file order for PLY; for PTX, scan by scan in the file's point order), the id the
// exports use.
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/number_lists.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "io/dataset_io.h"
#include "selection/region_growing.h"
#include "selection/shape_selection.h"
#include "spatial/octree.h"

namespace pcan::cli {

namespace {

struct SelectOptions {
  std::vector<std::string> inputs;
  bool count = false, json = false, quiet = false;
  // sphere, box, obb
  std::string centre, min, max, axes, extents;
  double radius = 0;
  // region
  std::size_t scan = 0;
  std::string seed, mode = "colour";
  double threshold = 0;
};

int usage(const std::string& message) {
  std::fprintf(stderr, "pcannotate: %s\n", message.c_str());
  return 2;
}

void print(const SelectOptions& o, const std::vector<std::uint32_t>& points,
           const std::vector<std::uint32_t>* invalidPixels, const core::PanoramicMap* map) {
  if (o.count) {
    std::printf("%zu\n", points.size());
    return;
  }
  if (!o.json) {
    for (std::uint32_t id : points) std::printf("%u\n", id);
    return;
  }
  std::string out = "{\"points\":[";
  for (std::size_t i = 0; i < points.size(); ++i) out += (i ? "," : "") + std::to_string(points[i]);
  out += "]";
  if (invalidPixels && map) {
    // [row, col] pairs, row within a PTX column as for --seed
    out += ",\"invalidPixels\":[";
    for (std::size_t i = 0; i < invalidPixels->size(); ++i) {
      const std::uint32_t p = (*invalidPixels)[i];
      out += (i ? ",[" : "[") + std::to_string(p / map->cols) + "," + std::to_string(p % map->cols) + "]";
    }
    out += "]";
  }
  out += "}\n";
  std::fputs(out.c_str(), stdout);
}

core::Result<core::Dataset> load(const SelectOptions& o, bool needNormals, TerminalProgress& progress) {
  io::LoadOptions load;
  load.normals = needNormals ? io::NormalsOnLoad::WhenMissing : io::NormalsOnLoad::Skip;
  load.progress = &progress;
  auto d = io::loadDataset(o.inputs, load);
  progress.finish();
  return d;
}

int runShape(const SelectOptions& o, const std::string& tool) {
  Eigen::Vector3d centre, min, max, extents;
  Eigen::Matrix3d axes;
  if (tool == "sphere" && !parsePoint(o.centre, centre)) return usage("--center must be X,Y,Z");
  if (tool == "box" && (!parsePoint(o.min, min) || !parsePoint(o.max, max))) {
    return usage("--min and --max must be X,Y,Z");
  }
  if (tool == "obb") {
    std::array<double, 9> a{};
    if (!parsePoint(o.centre, centre) || !parsePoint(o.extents, extents) || !parseNumberList(o.axes, a)) {
      return usage("obb needs --center X,Y,Z, --axes of nine numbers (three unit axes) and --extents X,Y,Z");
    }
    for (int c = 0; c < 3; ++c) axes.col(c) = Eigen::Vector3d(a[3 * c], a[3 * c + 1], a[3 * c + 2]);
    if (!(axes.transpose() * axes).isIdentity(1e-6)) return usage("--axes must be three orthogonal unit vectors");
  }
  TerminalProgress progress(o.quiet);
  auto d = load(o, false, progress);
  if (!d) return reportError(d.error());
  const core::PointCloud& cloud = d.value().cloud;
  const spatial::Octree tree(cloud);
  std::vector<std::uint32_t> ids;
  if (tool == "sphere") ids = selection::selectSphere(tree, cloud, centre, o.radius);
  if (tool == "box") ids = selection::selectBox(tree, cloud, min, max);
  if (tool == "obb") ids = selection::selectOrientedBox(tree, cloud, centre, axes, extents / 2);
  print(o, ids, nullptr, nullptr);
  return 0;
}

int runRegion(const SelectOptions& o) {
  std::array<double, 2> seed{};
  if (!parseNumberList(o.seed, seed) || seed[0] < 0 || seed[1] < 0 || seed[0] > 4e9 || seed[1] > 4e9 ||
      seed[0] != std::floor(seed[0]) || seed[1] != std::floor(seed[1])) {
    return usage("--seed must be ROW,COL (whole numbers)");
  }
  if (o.mode != "colour" && o.mode != "normal") return usage("--mode must be colour or normal");
  const auto similarity = o.mode == "colour" ? selection::Similarity::Colour : selection::Similarity::Normal;
  TerminalProgress progress(o.quiet);
  auto d = load(o, similarity == selection::Similarity::Normal, progress);
  if (!d) return reportError(d.error());
  const auto row = static_cast<std::uint32_t>(seed[0]), col = static_cast<std::uint32_t>(seed[1]);
  auto g = selection::RegionGrowth::grow(d.value(), o.scan, row, col, similarity);
  if (!g) return reportError(g.error());
  const selection::PixelSelection s = g.value().at(o.threshold);
  print(o, s.points, &s.invalidPixels, &d.value().maps[o.scan]);
  return 0;
}

}  // namespace

void addSelectCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<SelectOptions>();
  CLI::App* select = app.add_subcommand("select", "Run a selection tool and print the selected point ids");
  select->require_subcommand(1);
  auto common = [o](CLI::App* cmd) {
    cmd->add_option("inputs", o->inputs, "PLY, PTX (several PTX make one dataset) or PCF")->required();
    cmd->add_flag("--count", o->count, "Print only how many points are selected");
    cmd->add_flag("--json", o->json, "Print {\"points\": [...], \"invalidPixels\": [[row, col], ...]}");
    cmd->add_flag("-q,--quiet", o->quiet, "No progress bar");
  };
  CLI::App* sphere = select->add_subcommand("sphere", "Points within --radius of --center (global frame, metres)");
  sphere->add_option("--center", o->centre, "X,Y,Z")->required();
  sphere->add_option("--radius", o->radius, "Metres")->required()->check(CLI::NonNegativeNumber);
  common(sphere);
  sphere->callback([o, &exitCode] { exitCode = runShape(*o, "sphere"); });

  CLI::App* box = select->add_subcommand("box", "Points in the axis-aligned box (bounds included)");
  box->add_option("--min", o->min, "X,Y,Z")->required();
  box->add_option("--max", o->max, "X,Y,Z")->required();
  common(box);
  box->callback([o, &exitCode] { exitCode = runShape(*o, "box"); });

  CLI::App* obb = select->add_subcommand("obb", "Points in an oriented box");
  obb->add_option("--center", o->centre, "X,Y,Z")->required();
  obb->add_option("--axes", o->axes, "Three unit axes, X1,Y1,Z1,X2,Y2,Z2,X3,Y3,Z3")->required();
  obb->add_option("--extents", o->extents, "Full side lengths along the axes, metres")->required();
  common(obb);
  obb->callback([o, &exitCode] { exitCode = runShape(*o, "obb"); });

  CLI::App* region = select->add_subcommand("region", "Region growing on a scan's panoramic map");
  region->add_option("--scan", o->scan, "Which scan (0 = the first map)");
  region
      ->add_option("--seed", o->seed,
                   "ROW,COL: ROW within a PTX column, COL the column (PTX point number COL x rows + ROW)")
      ->required();
  region->add_option("--mode", o->mode, "colour (RGB distance) or normal (angle in degrees)");
  region->add_option("--threshold", o->threshold, "RGB units or degrees")->required()->check(CLI::NonNegativeNumber);
  common(region);
  region->callback([o, &exitCode] { exitCode = runRegion(*o); });
}

}  // namespace pcan::cli
