// pcannotate select TOOL [ARGS] IN...: runs a selection tool headlessly (selection/) and prints
// the selected point ids, one per line, ascending; --count prints their number, --json the ids
// and, for panorama tools, the invalid pixels. A point's id is its index among the valid points in
// input order (file order for PLY; for PTX, scan by scan in the file's point order), the id the
// exports use.
#include <CLI/CLI.hpp>
#include <algorithm>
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
#include "io/selection/camera_file.h"
#include "io/selection/id_list.h"
#include "selection/cluster_selection.h"
#include "selection/object_selection.h"
#include "selection/pixel_selection.h"
#include "selection/region_growing.h"
#include "selection/scan_completion.h"
#include "selection/screen_selection.h"
#include "selection/shape_selection.h"
#include "spatial/kd_tree.h"
#include "spatial/octree.h"

namespace pcan::cli {

namespace {

struct SelectOptions {
  std::vector<std::string> inputs;
  bool count = false, json = false, quiet = false;
  // sphere, box, obb
  std::string centre, min, max, axes, extents;
  double radius = 0;
  // region, pixel
  std::size_t scan = 0;
  std::string seed, mode = "colour", pixel;
  double threshold = 0;
  // frustum, lasso, brush, point; complete
  std::string camera, rect, polygon, at, depth, path, ids;
  double brushRadius = 10;
  bool through = false;
  double pointSize = 3, depthTolerance = 0.05, tolerance = 4;
  // object
  std::uint32_t point = 0;
  std::string objectMode = "smooth";
  double angle = 8, colourDistance = -1, gap = 0.05;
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

core::Result<core::Dataset> load(const SelectOptions& o, bool needNormals,
                                 io::NormalsOnLoad normals = io::NormalsOnLoad::WhenMissing) {
  TerminalProgress progress(o.quiet);
  io::LoadOptions load;
  load.normals = needNormals ? normals : io::NormalsOnLoad::Skip;
  load.progress = &progress;
  auto d = io::loadDataset(o.inputs, load);
  progress.finish();
  return d;
}

// "ROW,COL" of a panoramic map: whole numbers within 32 bits.
bool parsePixel(const std::string& text, std::uint32_t& row, std::uint32_t& col) {
  std::array<double, 2> v{};
  if (!parseNumberList(text, v)) return false;
  for (double x : v) {
    if (x < 0 || x > 4e9 || x != std::floor(x)) return false;
  }
  row = static_cast<std::uint32_t>(v[0]);
  col = static_cast<std::uint32_t>(v[1]);
  return true;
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
  auto d = load(o, false);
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
  std::uint32_t row = 0, col = 0;
  if (!parsePixel(o.seed, row, col)) return usage("--seed must be ROW,COL (whole numbers)");
  if (o.mode != "colour" && o.mode != "normal") return usage("--mode must be colour or normal");
  const auto similarity = o.mode == "colour" ? selection::Similarity::Colour : selection::Similarity::Normal;
  auto d = load(o, similarity == selection::Similarity::Normal);
  if (!d) return reportError(d.error());
  auto g = selection::RegionGrowth::grow(d.value(), o.scan, row, col, similarity);
  if (!g) return reportError(g.error());
  const selection::PixelSelection s = g.value().at(o.threshold);
  print(o, s.points, &s.invalidPixels, &d.value().maps[o.scan]);
  return 0;
}

// "X,Y,X,Y,...": an even count of at least `pairs` numbers (0: any).
bool parsePairs(const std::string& text, std::vector<Eigen::Vector2d>& out, std::size_t pairs) {
  const std::size_t count = text.empty() ? 0 : static_cast<std::size_t>(std::count(text.begin(), text.end(), ',')) + 1;
  if (count % 2 != 0 || count < 2 * pairs) return false;
  std::vector<double> v(count);
  if (!parseNumberList(text, v)) return false;
  out.clear();
  for (std::size_t i = 0; i < count; i += 2) out.emplace_back(v[i], v[i + 1]);
  return true;
}

int runScreen(const SelectOptions& o, const std::string& tool) {
  auto camera = io::readCameraFile(o.camera);
  if (!camera) return reportError(camera.error());
  std::vector<Eigen::Vector2d> points;
  if (tool == "frustum" && (!parsePairs(o.rect, points, 2) || points.size() != 2)) {
    return usage("--rect must be X0,Y0,X1,Y1 (pixels)");
  }
  if (tool == "lasso" && !parsePairs(o.polygon, points, 3))
    return usage("--polygon must be X,Y,X,Y,X,Y,... (3 vertices or more)");
  if (tool == "point" && (!parsePairs(o.at, points, 1) || points.size() != 1))
    return usage("--at must be X,Y (pixels)");
  if (tool == "brush" && !parsePairs(o.path, points, 1)) return usage("--path must be X,Y,X,Y,... (1 vertex or more)");
  selection::ScreenOptions screen;
  screen.visibleOnly = !o.through;
  screen.pointSizePx = o.pointSize;
  screen.depthToleranceM = o.depthTolerance;
  if (!o.depth.empty()) {
    std::array<double, 2> range{};
    if (!parseNumberList(o.depth, range) || range[0] > range[1]) return usage("--depth must be NEAR,FAR (metres)");
    screen.depthRange = std::pair{range[0], range[1]};
  }
  auto d = load(o, false);
  if (!d) return reportError(d.error());
  const core::PointCloud& cloud = d.value().cloud;
  const spatial::Octree tree(cloud);
  if (tool == "point") {
    auto picked = selection::pickPoint(camera.value(), cloud, tree, points[0].x(), points[0].y(), o.tolerance);
    if (!picked) return reportError(picked.error());
    std::vector<std::uint32_t> ids;
    if (picked.value()) ids.push_back(*picked.value());
    print(o, ids, nullptr, nullptr);
    return 0;
  }
  auto r = tool == "frustum" ? selection::selectRectangle(camera.value(), cloud, tree, points[0].x(), points[0].y(),
                                                          points[1].x(), points[1].y(), screen)
           : tool == "lasso" ? selection::selectLasso(camera.value(), cloud, tree, points, screen)
                             : selection::selectBrush(camera.value(), cloud, tree, points, o.brushRadius, screen);
  if (!r) return reportError(r.error());
  print(o, r.value().ids, nullptr, nullptr);
  return 0;
}

int runComplete(const SelectOptions& o) {
  auto ids = io::readIdList(o.ids);
  if (!ids) return reportError(ids.error());
  auto d = load(o, true);
  if (!d) return reportError(d.error());
  const core::PointCloud& cloud = d.value().cloud;
  const spatial::KdTree tree(cloud);
  auto completed = selection::completeAcrossScans(cloud, tree, ids.value());
  if (!completed) return reportError(completed.error());
  print(o, completed.value(), nullptr, nullptr);
  return 0;
}

int runObject(const SelectOptions& o) {
  if (o.objectMode != "smooth" && o.objectMode != "cluster") return usage("--mode must be smooth or cluster");
  auto d = load(o, true);
  if (!d) return reportError(d.error());
  if (o.objectMode == "smooth" && d.value().cloud.curvature.size() != d.value().cloud.pointCount()) {
    d = load(o, true, io::NormalsOnLoad::Recompute);  // the file's normals came without curvature
    if (!d) return reportError(d.error());
  }
  const core::PointCloud& cloud = d.value().cloud;
  const spatial::KdTree tree(cloud);
  if (o.objectMode == "cluster") {
    selection::ClusterGrowth growth;
    growth.toleranceM = o.gap;
    auto r = selection::selectCluster(cloud, tree, o.point, growth);
    if (!r) return reportError(r.error());
    print(o, r.value().ids, nullptr, nullptr);
    return 0;
  }
  selection::SmoothGrowth growth;
  growth.maxAngleDeg = o.angle;
  growth.maxColourDistance = o.colourDistance;
  auto r = selection::selectSmoothRegion(cloud, tree, o.point, growth);
  if (!r) return reportError(r.error());
  print(o, r.value(), nullptr, nullptr);
  return 0;
}

int runPixel(const SelectOptions& o) {
  std::uint32_t row = 0, col = 0;
  if (!parsePixel(o.pixel, row, col)) return usage("--pixel must be ROW,COL (whole numbers)");
  auto d = load(o, false);
  if (!d) return reportError(d.error());
  auto p = selection::pixelSelection(d.value(), o.scan, row, col);
  if (!p) return reportError(p.error());
  print(o, p.value().points, &p.value().invalidPixels, &d.value().maps[o.scan]);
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

  CLI::App* object = select->add_subcommand("object", "One click in 3D: the smooth surface or the object around a point");
  object->add_option("--seed", o->point, "The clicked point's id")->required();
  object->add_option("--mode", o->objectMode,
                     "smooth (grow while the surface stays smooth) or cluster (the dominant planes set aside, the "
                     "points within --gap of one another)");
  object->add_option("--angle", o->angle, "smooth: largest normal angle between neighbours, degrees (8)")
      ->check(CLI::Range(0.0, 90.0));
  object->add_option("--colour-distance", o->colourDistance, "smooth: also keep neighbours' colours this close (RGB)")
      ->check(CLI::NonNegativeNumber);
  object->add_option("--gap", o->gap, "cluster: largest gap inside an object, metres (0.05)")
      ->check(CLI::PositiveNumber);
  common(object);
  object->callback([o, &exitCode] { exitCode = runObject(*o); });

  CLI::App* complete =
      select->add_subcommand("complete", "Add the other scans' points on the same surface as the listed points");
  complete->add_option("--ids", o->ids, "File of point ids, one per line (what select prints)")->required();
  common(complete);
  complete->callback([o, &exitCode] { exitCode = runComplete(*o); });

  CLI::App* pixel =
      select->add_subcommand("pixel", "The point of one pixel of a scan's panoramic map (or the invalid pixel)");
  pixel->add_option("--scan", o->scan, "Which scan (0 = the first map)");
  pixel->add_option("--pixel", o->pixel, "ROW,COL as for region --seed")->required();
  common(pixel);
  pixel->callback([o, &exitCode] { exitCode = runPixel(*o); });

  auto screenOptions = [o](CLI::App* cmd) {
    cmd->add_option("--camera", o->camera, "Camera file (docs/formats.md): view, projection, width, height")
        ->required();
    cmd->add_flag("--through", o->through, "Select at every depth, not only the visible (front-most) points");
    cmd->add_option("--point-size", o->pointSize, "Drawn point size in pixels, for visibility (default 3)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--depth-tolerance", o->depthTolerance, "Metres behind the front surface still visible (0.05)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--depth", o->depth, "NEAR,FAR: only points at these distances from the camera (metres)");
  };
  CLI::App* frustum = select->add_subcommand("frustum", "Points seen inside a screen rectangle");
  frustum->add_option("--rect", o->rect, "X0,Y0,X1,Y1 in pixels, y down from the top-left")->required();
  screenOptions(frustum);
  common(frustum);
  frustum->callback([o, &exitCode] { exitCode = runScreen(*o, "frustum"); });

  CLI::App* lasso = select->add_subcommand("lasso", "Points seen inside a polygon drawn on screen (even-odd rule)");
  lasso->add_option("--polygon", o->polygon, "X,Y,X,Y,... in pixels, at least 3 vertices")->required();
  screenOptions(lasso);
  common(lasso);
  lasso->callback([o, &exitCode] { exitCode = runScreen(*o, "lasso"); });

  CLI::App* brush = select->add_subcommand("brush", "Points seen within --radius pixels of the cursor's path");
  brush->add_option("--path", o->path, "X,Y,X,Y,... in pixels, at least 1 vertex")->required();
  brush->add_option("--radius", o->brushRadius, "Brush radius in pixels (default 10)")->check(CLI::NonNegativeNumber);
  screenOptions(brush);
  common(brush);
  brush->callback([o, &exitCode] { exitCode = runScreen(*o, "brush"); });

  CLI::App* point = select->add_subcommand("point", "The point under the cursor (nearest the camera)");
  point->add_option("--camera", o->camera, "Camera file (docs/formats.md)")->required();
  point->add_option("--at", o->at, "X,Y in pixels")->required();
  point->add_option("--tolerance", o->tolerance, "Pixels from the cursor (default 4)")->check(CLI::NonNegativeNumber);
  common(point);
  point->callback([o, &exitCode] { exitCode = runScreen(*o, "point"); });
}

}  // namespace pcan::cli
