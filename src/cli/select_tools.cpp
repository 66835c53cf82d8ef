#include "cli/select_tools.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>

#include "cli/number_checks.h"
#include "cli/number_lists.h"
#include "io/selection/camera_file.h"
#include "io/selection/id_list.h"
#include "selection/cluster_selection.h"
#include "selection/object_selection.h"
#include "selection/pixel_selection.h"
#include "document/object_click.h"
#include "selection/region_growing.h"
#include "selection/screen_selection.h"
#include "selection/shape_selection.h"
#include "spatial/octree.h"

namespace pcan::cli {

namespace {

core::Error usage(const std::string& message) {
  return core::makeError(core::ErrorCode::InvalidArgument, "usage: " + message);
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

core::Error unbuilt(const char* index) {
  return core::makeError(core::ErrorCode::IoFailure, std::string("the ") + index + " could not be built (out of memory?)");
}

core::Result<ToolSelection> runShape(const SelectOptions& o, const std::string& tool, document::IndexCache& indexes) {
  const core::Dataset& d = indexes.dataset();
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
  const auto octree = indexes.octree();
  if (!octree) return unbuilt("octree");
  const spatial::Octree& tree = *octree;
  ToolSelection s;
  if (tool == "sphere") s.points = selection::selectSphere(tree, d.cloud, centre, o.radius);
  if (tool == "box") s.points = selection::selectBox(tree, d.cloud, min, max);
  if (tool == "obb") s.points = selection::selectOrientedBox(tree, d.cloud, centre, axes, extents / 2);
  return s;
}

core::Result<ToolSelection> runRegion(const SelectOptions& o, document::IndexCache& indexes) {
  std::uint32_t row = 0, col = 0;
  if (!parsePixel(o.seed, row, col)) return usage("--seed must be ROW,COL (whole numbers)");
  if (o.mode != "colour" && o.mode != "normal") return usage("--mode must be colour or normal");
  const auto similarity = o.mode == "colour" ? selection::Similarity::Colour : selection::Similarity::Normal;
  auto hierarchy = indexes.regionHierarchy(o.scan, similarity);
  if (!hierarchy) return hierarchy.error();
  auto g = selection::RegionGrowth::grow(hierarchy.value(), row, col);
  if (!g) return g.error();
  selection::PixelSelection p = g.value().at(o.threshold);
  return ToolSelection{std::move(p.points), std::move(p.invalidPixels), o.scan};
}

core::Result<ToolSelection> runPixel(const SelectOptions& o, const core::Dataset& d) {  // needs no index
  std::uint32_t row = 0, col = 0;
  if (!parsePixel(o.pixel, row, col)) return usage("--pixel must be ROW,COL (whole numbers)");
  auto p = selection::pixelSelection(d, o.scan, row, col);
  if (!p) return p.error();
  return ToolSelection{std::move(p.value().points), std::move(p.value().invalidPixels), o.scan};
}

core::Result<ToolSelection> runScreen(const SelectOptions& o, const std::string& tool, document::IndexCache& indexes) {
  const core::Dataset& d = indexes.dataset();
  std::vector<Eigen::Vector2d> points;
  if (tool == "frustum" && (!parsePairs(o.rect, points, 2) || points.size() != 2)) {
    return usage("--rect must be X0,Y0,X1,Y1 (pixels)");
  }
  if (tool == "lasso" && !parsePairs(o.polygon, points, 3)) {
    return usage("--polygon must be X,Y,X,Y,X,Y,... (3 vertices or more)");
  }
  if (tool == "point" && (!parsePairs(o.at, points, 1) || points.size() != 1)) return usage("--at must be X,Y (pixels)");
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
  auto camera = io::readCameraFile(o.camera);
  if (!camera) return camera.error();
  const auto octree = indexes.octree();
  if (!octree) return unbuilt("octree");
  const spatial::Octree& tree = *octree;
  ToolSelection s;
  if (tool == "point") {
    auto picked = selection::pickPoint(camera.value(), d.cloud, tree, points[0].x(), points[0].y(), o.tolerance);
    if (!picked) return picked.error();
    if (picked.value()) s.points.push_back(*picked.value());
    return s;
  }
  auto r = tool == "frustum" ? selection::selectRectangle(camera.value(), d.cloud, tree, points[0].x(), points[0].y(),
                                                          points[1].x(), points[1].y(), screen)
           : tool == "lasso" ? selection::selectLasso(camera.value(), d.cloud, tree, points, screen)
                             : selection::selectBrush(camera.value(), d.cloud, tree, points, o.brushRadius, screen);
  if (!r) return r.error();
  s.points = std::move(r.value().ids);
  return s;
}

core::Result<ToolSelection> runComplete(const SelectOptions& o, document::IndexCache& indexes) {
  auto ids = io::readIdList(o.ids);
  if (!ids) return ids.error();
  auto completed = document::completedAcrossScans(indexes, ids.value());
  if (!completed) return completed.error();
  return ToolSelection{std::move(completed).value(), {}, 0};
}

core::Result<ToolSelection> runObject(const SelectOptions& o, document::IndexCache& indexes) {
  if (o.objectMode != "smooth" && o.objectMode != "cluster") return usage("--mode must be smooth or cluster");
  // As the window does: over the document's octree and curvature.
  if (o.objectMode == "cluster") {
    selection::ClusterGrowth growth;
    growth.toleranceM = o.gap;
    auto r = document::wholeObjectAt(indexes, o.point, growth);
    if (!r) return r.error();
    return ToolSelection{std::move(r).value(), {}, 0};
  }
  selection::SmoothGrowth growth;
  growth.maxAngleDeg = o.angle;
  growth.maxColourDistance = o.colourDistance;
  auto r = document::smoothSurfaceAt(indexes, o.point, growth);
  if (!r) return r.error();
  return ToolSelection{std::move(r).value(), {}, 0};
}

}  // namespace

bool toolNeedsNormals(const std::string& tool, const SelectOptions& o) {
  return tool == "object" || tool == "complete" || (tool == "region" && o.mode == "normal");
}

core::Result<ToolSelection> runTool(const std::string& tool, const SelectOptions& o, document::IndexCache& indexes) {
  if (tool == "sphere" || tool == "box" || tool == "obb") return runShape(o, tool, indexes);
  if (tool == "region") return runRegion(o, indexes);
  if (tool == "pixel") return runPixel(o, indexes.dataset());
  if (tool == "object") return runObject(o, indexes);
  if (tool == "complete") return runComplete(o, indexes);
  if (tool == "frustum" || tool == "lasso" || tool == "brush" || tool == "point") return runScreen(o, tool, indexes);
  return usage("no selection tool " + tool);
}

void addSelectTools(CLI::App& parent, const std::shared_ptr<SelectOptions>& options, bool withInputs,
                    const std::function<void(const std::string&)>& chosen) {
  SelectOptions* o = options.get();
  const auto tool = [&](const std::string& name, const std::string& description) {
    CLI::App* cmd = parent.add_subcommand(name, description);
    if (withInputs) {
      cmd->add_option("inputs", o->inputs, "A scan (PLY, PTX: several make one dataset, E57, PCD, LAS, PTS, XYZ) or a PCF")
          ->required();
      cmd->add_flag("--count", o->count, "Print only how many points are selected");
      cmd->add_flag("--json", o->json, "Print {\"points\": [...], \"invalidPixels\": [[row, col], ...]}");
      cmd->add_flag("-q,--quiet", o->quiet, "No progress bar");
    }
    cmd->callback([chosen, name] { chosen(name); });
    return cmd;
  };
  CLI::App* sphere = tool("sphere", "Points within --radius of --center (global frame, metres)");
  sphere->add_option("--center", o->centre, "X,Y,Z")->required();
  sphere->add_option("--radius", o->radius, "Metres")->required()->check(finiteAbove(0));

  CLI::App* box = tool("box", "Points in the axis-aligned box (bounds included)");
  box->add_option("--min", o->min, "X,Y,Z")->required();
  box->add_option("--max", o->max, "X,Y,Z")->required();

  CLI::App* obb = tool("obb", "Points in an oriented box");
  obb->add_option("--center", o->centre, "X,Y,Z")->required();
  obb->add_option("--axes", o->axes, "Three unit axes, X1,Y1,Z1,X2,Y2,Z2,X3,Y3,Z3")->required();
  obb->add_option("--extents", o->extents, "Full side lengths along the axes, metres")->required();

  CLI::App* region = tool("region", "Region growing on a scan's panoramic map");
  region->add_option("--scan", o->scan, "Which scan (0 = the first map)")->check(wholeNumberUpTo(65535));
  region
      ->add_option("--seed", o->seed,
                   "ROW,COL: ROW within a PTX column, COL the column (PTX point number COL x rows + ROW)")
      ->required();
  region->add_option("--mode", o->mode, "colour (RGB distance) or normal (angle in degrees)");
  region->add_option("--threshold", o->threshold, "RGB units or degrees")->required()->check(finiteAbove(0, true));

  CLI::App* object = tool("object", "One click in 3D: the smooth surface or the object around a point");
  object->add_option("--seed", o->point, "The clicked point's id")->required()->check(wholeNumberUpTo(4294967295u));
  object->add_option("--mode", o->objectMode,
                     "smooth (grow while the surface stays smooth) or cluster (the dominant planes set aside, the "
                     "points within --gap of one another)");
  object->add_option("--angle", o->angle, "smooth: largest normal angle between neighbours, degrees (8)")
      ->check(finiteBetween(0, 90));
  object->add_option("--colour-distance", o->colourDistance, "smooth: also keep neighbours' colours this close (RGB)")
      ->check(finiteAbove(0, true));
  object->add_option("--gap", o->gap, "cluster: largest gap inside an object, metres (0.05, at most 0.25)")
      ->check(finiteBetween(1e-6, 0.25));

  CLI::App* complete = tool("complete", "Add the other scans' points on the same surface as the listed points");
  complete->add_option("--ids", o->ids, "File of point ids, one per line (what select prints)")->required();

  CLI::App* pixel = tool("pixel", "The point of one pixel of a scan's panoramic map (or the invalid pixel)");
  pixel->add_option("--scan", o->scan, "Which scan (0 = the first map)")->check(wholeNumberUpTo(65535));
  pixel->add_option("--pixel", o->pixel, "ROW,COL as for region --seed")->required();

  const auto screenOptions = [o](CLI::App* cmd) {
    cmd->add_option("--camera", o->camera, "Camera file (docs/formats.md): view, projection, width, height")
        ->required();
    cmd->add_flag("--through", o->through, "Select at every depth, not only the visible (front-most) points");
    cmd->add_option("--point-size", o->pointSize, "Drawn point size in pixels, for visibility (default 3)")
        ->check(finiteAbove(0, true));
    cmd->add_option("--depth-tolerance", o->depthTolerance, "Metres behind the front surface still visible (0.05)")
        ->check(finiteAbove(0, true));
    cmd->add_option("--depth", o->depth, "NEAR,FAR: only points at these distances from the camera (metres)");
  };
  CLI::App* frustum = tool("frustum", "Points seen inside a screen rectangle");
  frustum->add_option("--rect", o->rect, "X0,Y0,X1,Y1 in pixels, y down from the top-left")->required();
  screenOptions(frustum);

  CLI::App* lasso = tool("lasso", "Points seen inside a polygon drawn on screen (even-odd rule)");
  lasso->add_option("--polygon", o->polygon, "X,Y,X,Y,... in pixels, at least 3 vertices")->required();
  screenOptions(lasso);

  CLI::App* brush = tool("brush", "Points seen within --radius pixels of the cursor's path");
  brush->add_option("--path", o->path, "X,Y,X,Y,... in pixels, at least 1 vertex")->required();
  brush->add_option("--radius", o->brushRadius, "Brush radius in pixels (default 10)")->check(finiteAbove(0, true));
  screenOptions(brush);

  CLI::App* point = tool("point", "The point under the cursor (nearest the camera)");
  point->add_option("--camera", o->camera, "Camera file (docs/formats.md)")->required();
  point->add_option("--at", o->at, "X,Y in pixels")->required();
  point->add_option("--tolerance", o->tolerance, "Pixels from the cursor (default 4)")->check(finiteAbove(0, true));
}

}  // namespace pcan::cli
