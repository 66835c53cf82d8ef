// pcannotate render IN -o OUT.png: a snapshot of a cloud and its annotation without a window, for
// the docs and for checks by eye: each point splatted into a depth buffer through the same Camera
// the selection tools take, coloured by its group (a packet's annotation) or its own colour, shaded
// by its normal.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "cli/annotated_input.h"
#include "document/dataset_loading.h"
#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/report.h"
#include "io/image/png_writer.h"
#include "io/selection/camera_file.h"
#include "selection/camera.h"
#include "selection/overview_camera.h"

namespace pcan::cli {

namespace {

struct RenderOptions {
  std::string input, output, camera, colour = "auto";
  int width = 960, height = 600;
  double pointSize = 2;
  double maxZ = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
};

// The colour a point is drawn in: its group's, else (auto, rgb) the file's own, else grey.
core::Rgb8 pointColour(const RenderOptions& o, const core::PointCloud& cloud, const annotation::Annotation* groups,
                       std::size_t i) {
  if (o.colour != "rgb" && groups) {
    const std::uint32_t g = groups->pointGroups()[i];
    if (g != core::kNoGroup) return groups->group(g)->attributes.colour;
    if (o.colour == "group") return {95, 95, 95};
  }
  if (o.colour != "group" && cloud.hasColours()) return cloud.colours[i];
  return {150, 150, 150};
}

int runRender(const RenderOptions& o) {
  if (o.colour != "auto" && o.colour != "group" && o.colour != "rgb") {
    std::fprintf(stderr, "pcannotate: --colour must be auto, group or rgb\n");
    return 2;
  }
  if (int refused = refuseBadOutput(o.output, {o.input}, {"PNG", "png"})) return refused;
  document::LoadOptions load;
  load.normals = document::NormalsOnLoad::WhenMissing;  // for the shading
  auto input = openAnnotated({o.input}, load);
  if (!input) return reportError(input.error());
  const core::Dataset& dataset = input.value()->dataset();
  // Only a packet's points are coloured by group: others are in none.
  const annotation::Annotation* groups = input.value()->packet() ? &input.value()->annotation() : nullptr;
  const core::PointCloud& cloud = dataset.cloud;
  selection::Camera camera;
  const selection::Overview overview = selection::overviewCamera(
      dataset, o.width, o.height, std::isnan(o.maxZ) ? std::nullopt : std::optional<double>(o.maxZ));
  const double maxZ = overview.maxZ.value_or(std::numeric_limits<double>::infinity());
  if (!o.camera.empty()) {
    auto c = io::readCameraFile(o.camera);
    if (!c) return reportError(c.error());
    camera = c.value();
  } else {
    camera = overview.camera;
  }
  if (auto s = camera.validate(); !s) return reportError(s.error());
  const selection::Projector projector(camera, cloud);
  const Eigen::Vector3d view = -camera.view.block<1, 3>(2, 0).transpose().normalized();  // the camera looks down -z
  const auto w = static_cast<std::size_t>(camera.width), h = static_cast<std::size_t>(camera.height);
  std::vector<float> depth(w * h, std::numeric_limits<float>::infinity());
  std::vector<std::uint8_t> rgb(w * h * 3, 255);
  const int r = std::max(0, static_cast<int>(o.pointSize / 2));
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    if (cloud.globalPosition(i).z() > maxZ) continue;
    const auto s = projector.project(cloud.positions[i]);
    if (!s || !(s->x >= 0 && s->x < camera.width && s->y >= 0 && s->y < camera.height)) continue;
    ++drawn;
    const core::Rgb8 c = pointColour(o, cloud, groups, i);
    double shade = 1;
    if (cloud.hasNormals()) {
      const core::Vec3f& n = cloud.normals[i];
      shade = 0.55 + 0.45 * std::abs(view.dot(Eigen::Vector3d(n.x, n.y, n.z)));
    }
    const int px = static_cast<int>(s->x), py = static_cast<int>(s->y);
    for (int y = std::max(0, py - r); y <= std::min(camera.height - 1, py + r); ++y) {
      for (int x = std::max(0, px - r); x <= std::min(camera.width - 1, px + r); ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        if (static_cast<float>(s->depth) >= depth[k]) continue;
        depth[k] = static_cast<float>(s->depth);
        rgb[3 * k] = static_cast<std::uint8_t>(c.r * shade);
        rgb[3 * k + 1] = static_cast<std::uint8_t>(c.g * shade);
        rgb[3 * k + 2] = static_cast<std::uint8_t>(c.b * shade);
      }
    }
  }
  if (drawn == 0) {
    const auto [lo, hi] = cloud.localBounds();
    std::fprintf(stderr, "pcannotate: %s: nothing to draw: no point is in view%s (the cloud spans z %.3f to %.3f)\n",
                 o.input.c_str(), overview.maxZ ? " at or below --max-z" : "", cloud.origin.z() + lo.z(),
                 cloud.origin.z() + hi.z());
    return 1;
  }
  if (auto s = io::writePng(o.output, camera.width, camera.height, rgb); !s) return reportError(s.error());
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand("render", "A PNG snapshot of a cloud, coloured by group or by its colours");
  render->add_option("input", o->input, "A packet's PCF (coloured by its annotation's groups), PLY or PTX")->required();
  render->add_option("-o,--output", o->output, "OUT.png")->required();
  render->add_option("--camera", o->camera, "Camera file (docs/formats.md); default: the whole cloud from above at 50 degrees, an indoor scan's ceiling cut away");
  render->add_option("--width", o->width, "Pixels (960)")->check(CLI::Range(16, 8192));
  render->add_option("--height", o->height, "Pixels (600)")->check(CLI::Range(16, 8192));
  render->add_option("--point-size", o->pointSize, "Pixels (2)")->check(finiteBetween(1, 32));
  render->add_option("--colour", o->colour, "auto (default: groups' colours over the file's own), group (in no group: dark grey) or rgb (the file's)");
  render->add_option("--max-z", o->maxZ, "Leave out points above this height, global frame (default: an indoor scan's top 10 %, its ceiling)")
      ->check(finiteNumber());
  render->callback([o, &exitCode] { exitCode = runRender(*o); });
}

}  // namespace pcan::cli
