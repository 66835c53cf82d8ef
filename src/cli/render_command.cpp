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
#include <string>

#include "cli/annotated_input.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "io/image/png_writer.h"
#include "io/selection/camera_file.h"
#include "selection/camera.h"

namespace pcan::cli {

namespace {

struct RenderOptions {
  std::string input, output, camera, colour = "group";
  int width = 960, height = 600;
  double pointSize = 2, maxZ = std::numeric_limits<double>::infinity();
};

// Above a corner of the bounding box, looking at its centre.
selection::Camera defaultCamera(const core::PointCloud& cloud, const RenderOptions& o) {
  const auto [lo, hi] = cloud.localBounds();
  const Eigen::Vector3d a = cloud.origin + lo.cast<double>();
  Eigen::Vector3d b = cloud.origin + hi.cast<double>();
  b.z() = std::min(b.z(), o.maxZ);
  const Eigen::Vector3d centre = 0.5 * (a + b), size = b - a;
  const Eigen::Vector3d eye = centre + Eigen::Vector3d(-0.55 * size.x(), -0.95 * size.y(), 0.9 * size.norm());
  return selection::Camera::lookingAt(eye, centre, 45, o.width, o.height, 0.05, 10 * size.norm() + 1);
}

int runRender(const RenderOptions& o) {
  if (o.colour != "group" && o.colour != "rgb") {
    std::fprintf(stderr, "pcannotate: --colour must be group or rgb\n");
    return 2;
  }
  io::LoadOptions load;
  load.normals = io::NormalsOnLoad::WhenMissing;  // for the shading
  auto input = AnnotatedInput::open({o.input}, load);
  if (!input) return reportError(input.error());
  const core::Dataset& dataset = input.value().dataset();
  // Only a packet's points are coloured by group: others are in none.
  const annotation::Annotation* groups = input.value().isPacket() ? &input.value().annotation() : nullptr;
  const core::PointCloud& cloud = dataset.cloud;
  selection::Camera camera;
  if (!o.camera.empty()) {
    auto c = io::readCameraFile(o.camera);
    if (!c) return reportError(c.error());
    camera = c.value();
  } else {
    camera = defaultCamera(cloud, o);
  }
  if (auto s = camera.validate(); !s) return reportError(s.error());
  const selection::Projector projector(camera, cloud);
  const Eigen::Vector3d view = -camera.view.block<1, 3>(2, 0).transpose().normalized();  // the camera looks down -z
  const auto w = static_cast<std::size_t>(camera.width), h = static_cast<std::size_t>(camera.height);
  std::vector<float> depth(w * h, std::numeric_limits<float>::infinity());
  std::vector<std::uint8_t> rgb(w * h * 3, 255);
  const int r = std::max(0, static_cast<int>(o.pointSize / 2));
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    if (cloud.globalPosition(i).z() > o.maxZ) continue;
    const auto s = projector.project(cloud.positions[i]);
    if (!s || !(s->x >= 0 && s->x < camera.width && s->y >= 0 && s->y < camera.height)) continue;
    core::Rgb8 c{150, 150, 150};
    if (o.colour == "rgb" && cloud.hasColours()) c = cloud.colours[i];
    if (o.colour == "group" && groups) {
      const std::uint32_t g = groups->pointGroups()[i];
      c = g == core::kNoGroup ? core::Rgb8{95, 95, 95} : groups->group(g)->attributes.colour;
    }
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
  if (auto s = io::writePng(o.output, camera.width, camera.height, rgb); !s) return reportError(s.error());
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand("render", "A PNG snapshot of a cloud, coloured by group or by its colours");
  render->add_option("input", o->input, "A packet's PCF (coloured by its annotation's groups), PLY or PTX")->required();
  render->add_option("-o,--output", o->output, "OUT.png")->required();
  render->add_option("--camera", o->camera, "Camera file (docs/formats.md); default: above a corner, at the centre");
  render->add_option("--width", o->width, "Pixels (960)")->check(CLI::Range(16, 8192));
  render->add_option("--height", o->height, "Pixels (600)")->check(CLI::Range(16, 8192));
  render->add_option("--point-size", o->pointSize, "Pixels (2)")->check(CLI::Range(1.0, 32.0));
  render->add_option("--colour", o->colour, "group (default: in no group is dark grey) or rgb");
  render->add_option("--max-z", o->maxZ, "Leave out points above this height (a ceiling), global frame");
  render->callback([o, &exitCode] { exitCode = runRender(*o); });
}

}  // namespace pcan::cli
