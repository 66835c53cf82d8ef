// pcannotate segment planes IN... -o OUT.pcf: global plane detection (segmentation/), each plane
// a group Plane_<k> with its plane primitive, written as the packet OUT.pcf with its annotation
// (OUT.glf + OUT.slf); an input packet's own annotation is kept and added to. pcannotate segment
// fit PACKET --ids FILE|--group G [--accept TYPE]: each shape type fitted to a selection, and the
// accepted one made a group of the packet's annotation.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "cli/annotated_input.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "io/common/json_writer.h"
#include "io/dataset_io.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "io/selection/id_list.h"
#include "segmentation/result_groups.h"
#include "segmentation/shape_fitting.h"
#include "session/annotation_session.h"

namespace pcan::cli {

namespace {

struct SegmentOptions {
  std::vector<std::string> inputs;
  std::string output, scope = "unlocked";
  std::string ids, group, accept;  // segment fit
  std::string method = "ransac";
  double epsilon = 0, clusterEpsilon = 0, normalDeg = 25.84, probability = 0.05;
  std::size_t minPoints = 0;
  bool raw = false, json = false, quiet = false;
};

// Both commands need normals (estimated when the input has none), with progress on stderr.
io::LoadOptions loadWithNormals(TerminalProgress& progress) {
  io::LoadOptions load;
  load.progress = &progress;
  load.normals = io::NormalsOnLoad::WhenMissing;
  return load;
}

void print(const SegmentOptions& o, const segmentation::PlaneDetection& d, const annotation::Annotation& a,
           const std::vector<std::uint32_t>& ids) {
  if (o.json) {
    std::string s = "{\"coverage\":" + io::jsonNumber(d.coverage()) + ",\"epsilon\":" + io::jsonNumber(d.epsilonM) +
                    ",\"clusterEpsilon\":" + io::jsonNumber(d.clusterEpsilonM) + ",\"planes\":[";
    for (std::size_t k = 0; k < d.planes.size(); ++k) {
      const segmentation::DetectedPlane& p = d.planes[k];
      s += k ? "," : "";
      s += "{\"group\":" + std::to_string(ids[k]) + ",\"name\":" + io::jsonString(a.group(ids[k])->attributes.name);
      s += ",\"points\":" + std::to_string(p.inliers.size()) + ",\"normal\":[" + io::jsonNumber(p.normal.x()) + ",";
      s += io::jsonNumber(p.normal.y()) + "," + io::jsonNumber(p.normal.z()) + "],\"d\":" + io::jsonNumber(p.offset);
      s += ",\"noise\":" + io::jsonNumber(p.noiseM) + "}";
    }
    s += "]}\n";
    std::fputs(s.c_str(), stdout);
    return;
  }
  std::printf("%-10s %10s %28s %12s %10s\n", "group", "points", "normal", "d (m)", "noise (m)");
  for (std::size_t k = 0; k < d.planes.size(); ++k) {
    const segmentation::DetectedPlane& p = d.planes[k];
    std::printf("%-10s %10zu %9.5f %9.5f %9.5f %12.4f %10.4f\n", a.group(ids[k])->attributes.name.c_str(),
                p.inliers.size(), p.normal.x(), p.normal.y(), p.normal.z(), p.offset, p.noiseM);
  }
  std::printf("%zu planes, coverage %.3f of %zu points (epsilon %.4f m, cluster epsilon %.4f m, at least %zu points)\n",
              d.planes.size(), d.coverage(), d.considered, d.epsilonM, d.clusterEpsilonM, d.minPoints);
}

int runPlanes(const SegmentOptions& o) {
  const segmentation::SegmentScope scope = o.scope == "all"        ? segmentation::SegmentScope::All
                                           : o.scope == "selected" ? segmentation::SegmentScope::SelectedGroups
                                                                   : segmentation::SegmentScope::AllButLocked;
  if (o.scope != "all" && o.scope != "selected" && o.scope != "unlocked") {
    std::fprintf(stderr, "pcannotate: --scope must be unlocked, all or selected\n");
    return 2;
  }
  if (std::filesystem::path(o.output).extension() != ".pcf") {
    std::fprintf(stderr, "pcannotate: -o must name a .pcf (its annotation goes beside it)\n");
    return 2;
  }
  TerminalProgress progress(o.quiet);
  auto loaded = AnnotatedInput::open(o.inputs, loadWithNormals(progress));
  if (!loaded) return reportError(loaded.error(), &progress);
  AnnotatedInput& l = loaded.value();
  segmentation::PlaneDetectionOptions options;
  if (o.epsilon > 0) options.epsilonM = o.epsilon;
  if (o.clusterEpsilon > 0) options.clusterEpsilonM = o.clusterEpsilon;
  if (o.minPoints > 0) options.minPoints = o.minPoints;
  options.normalThresholdDeg = o.normalDeg;
  options.probability = o.probability;
  options.refine = !o.raw;
  if (o.method != "ransac" && o.method != "region-growing") {
    std::fprintf(stderr, "pcannotate: --method must be ransac or region-growing\n");
    return 2;
  }
  options.method = o.method == "ransac" ? segmentation::PlaneMethod::EfficientRansac
                                        : segmentation::PlaneMethod::RegionGrowing;
  const std::vector<std::uint32_t> points = segmentation::pointsInScope(l.annotation(), scope);
  if (points.empty()) {
    progress.finish();
    std::fprintf(stderr, "pcannotate: no points in scope %s\n", o.scope.c_str());
    return 1;
  }
  auto detected = segmentation::detectPlanes(l.dataset().cloud, points, options, &progress);
  if (!detected) return reportError(detected.error(), &progress);
  auto ids = segmentation::addPlaneGroups(l.annotation(), detected.value());
  if (!ids) return reportError(ids.error(), &progress);
  progress.report(1.0, "writing");
  const session::AnnotationPaths out = session::AnnotationPaths::of(o.output);
  if (auto s = io::writePacket(out.pcf, l.dataset()); !s) return reportError(s.error(), &progress);
  if (auto s = io::writeLabelling(out.glf, out.slf, l.annotation().toLabelling()); !s) {
    return reportError(s.error(), &progress);
  }
  progress.finish();
  print(o, detected.value(), l.annotation(), ids.value());
  return 0;
}

std::string primitiveJson(const core::Primitive& p) {
  std::string s = "[";
  for (int k = 0; k < core::primitiveParameterCount(p.type); ++k) {
    s += (k ? "," : "") + io::jsonNumber(p.parameters[static_cast<std::size_t>(k)]);
  }
  return s + "]";
}

void printFits(const SegmentOptions& o, const segmentation::FitReport& r) {
  if (o.json) {
    std::string s = "{\"points\":" + std::to_string(r.selection.size()) + ",\"epsilon\":" + io::jsonNumber(r.epsilonM);
    s += ",\"noise\":" + io::jsonNumber(r.noiseM) + ",\"fits\":[";
    for (std::size_t k = 0; k < r.fits.size(); ++k) {
      const segmentation::ShapeFit& f = r.fits[k];
      s += k ? "," : "";
      s += "{\"type\":" + io::jsonString(core::primitiveTypeName(f.type)) + ",\"found\":" + (f.found ? "true" : "false");
      s += ",\"coverage\":" + io::jsonNumber(f.coverage) + ",\"meanSquaredError\":" + io::jsonNumber(f.meanSquaredErrorM2);
      s += ",\"parameters\":" + (f.found ? primitiveJson(f.primitive) : std::string("null")) + "}";
    }
    s += "],\"quadric\":{\"coefficients\":[";
    for (std::size_t k = 0; k < 10; ++k) s += (k ? "," : "") + io::jsonNumber(r.quadric.coefficients[k]);
    s += "],\"meanSquaredError\":" + io::jsonNumber(r.quadric.meanSquaredErrorM2) + "},\"recommended\":";
    s += r.recommended ? io::jsonString(core::primitiveTypeName(*r.recommended)) : std::string("null");
    s += "}\n";
    std::fputs(s.c_str(), stdout);
    return;
  }
  std::printf("%-9s %9s %14s  %s\n", "type", "coverage", "rms error (m)", "parameters (global frame)");
  for (const segmentation::ShapeFit& f : r.fits) {
    const std::string name(core::primitiveTypeName(f.type));
    if (!f.found) {
      std::printf("%-9s %9s\n", name.c_str(), "none");
      continue;
    }
    std::string params;
    for (int k = 0; k < core::primitiveParameterCount(f.type); ++k) {
      char v[32];
      std::snprintf(v, sizeof v, "%s%.5g", k ? " " : "", f.primitive.parameters[static_cast<std::size_t>(k)]);
      params += v;
    }
    std::printf("%-9s %9.3f %14.5f  %s%s\n", name.c_str(), f.coverage, std::sqrt(f.meanSquaredErrorM2), params.c_str(),
                r.recommended == f.type ? "   <- recommended" : "");
  }
  std::printf("%-9s %9s %14.5f  (Taubin, ten coefficients with --json)\n", "quadric", "all",
              std::sqrt(r.quadric.meanSquaredErrorM2));
  std::printf("%zu points, noise %.4f m, epsilon %.4f m\n", r.selection.size(), r.noiseM, r.epsilonM);
}

int runFit(const SegmentOptions& o) {
  if (o.ids.empty() == o.group.empty()) {
    std::fprintf(stderr, "pcannotate: segment fit takes --ids FILE or --group G\n");
    return 2;
  }
  static const std::map<std::string, core::PrimitiveType> types{{"plane", core::PrimitiveType::Plane},
                                                               {"sphere", core::PrimitiveType::Sphere},
                                                               {"cylinder", core::PrimitiveType::Cylinder},
                                                               {"cone", core::PrimitiveType::Cone},
                                                               {"torus", core::PrimitiveType::Torus}};
  if (!o.accept.empty() && o.accept != "best" && !types.contains(o.accept)) {
    std::fprintf(stderr, "pcannotate: --accept must be best, plane, sphere, cylinder, cone or torus\n");
    return 2;
  }
  TerminalProgress progress(o.quiet);
  auto s = session::AnnotationSession::open(o.inputs[0], loadWithNormals(progress));
  if (!s) return reportError(s.error(), &progress);
  session::AnnotationSession& session = s.value();
  std::vector<std::uint32_t> selection;
  if (!o.ids.empty()) {
    auto ids = io::readIdList(o.ids);
    if (!ids) return reportError(ids.error(), &progress);
    selection = std::move(ids).value();
  } else {
    const auto& groups = session.annotation().groups();
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return std::to_string(g.first) == o.group || g.second.attributes.name == o.group;
    });
    if (it == groups.end()) {
      progress.finish();
      std::fprintf(stderr, "pcannotate: %s has no group %s\n", session.paths().glf.c_str(), o.group.c_str());
      return 1;
    }
    selection = session.annotation().pointsOf(it->first);
  }
  auto report = segmentation::fitShapes(session.dataset().cloud, selection, {}, &progress);
  if (!report) return reportError(report.error(), &progress);
  progress.finish();
  printFits(o, report.value());
  if (o.accept.empty()) return 0;
  const auto type = o.accept == "best" ? report.value().recommended : std::optional(types.at(o.accept));
  if (!type) {
    std::fprintf(stderr, "pcannotate: no type to recommend, nothing accepted\n");
    return 1;
  }
  if (auto j = session.startJournal(); !j) return reportError(j.error());
  auto id = segmentation::acceptFit(session.annotation(), report.value(), *type);
  if (!id) return reportError(id.error());
  if (auto saved = session.save(); !saved) return reportError(saved.error());
  if (!o.json) {
    std::printf("accepted: group %u (%s), saved %s\n", id.value(), session.annotation().group(id.value())->attributes.name.c_str(),
                session.paths().glf.c_str());
  }
  return 0;
}

}  // namespace

void addSegmentCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<SegmentOptions>();
  CLI::App* segment = app.add_subcommand("segment", "Shape detection");
  segment->require_subcommand(1);
  CLI::App* planes = segment->add_subcommand("planes", "Planes over the whole cloud, each a group with its plane");
  planes->add_option("inputs", o->inputs, "PLY, PTX (several make one dataset) or a PCF (its annotation is kept)")
      ->required();
  planes->add_option("-o,--output", o->output, "OUT.pcf: the packet, with OUT.glf + OUT.slf beside it")->required();
  planes->add_option("--epsilon", o->epsilon, "Distance to the plane, metres (1 % of the bounding box diagonal)")
      ->check(CLI::PositiveNumber);
  planes->add_option("--cluster-epsilon", o->clusterEpsilon, "Largest gap in a plane, metres (1 % of the diagonal)")
      ->check(CLI::PositiveNumber);
  planes->add_option("--normal-deg", o->normalDeg, "Largest angle between a point's normal and its plane's (25.84)")
      ->check(CLI::Range(0.0, 90.0));
  planes->add_option("--min-points", o->minPoints, "Fewest points of a plane (1 % of the points)");
  planes->add_option("--probability", o->probability, "RANSAC's chance of missing the largest plane (0.05)")
      ->check(CLI::Range(0.0001, 0.9999));
  planes->add_option("--scope", o->scope, "unlocked (default: every point but locked groups'), all, selected");
  planes->add_flag("--raw", o->raw, "CGAL's answer as it is, without the refinement");
  planes->add_option("--method", o->method, "ransac (CGAL's Efficient RANSAC, default) or region-growing");
  planes->add_flag("--json", o->json, "Print the planes as JSON");
  planes->add_flag("-q,--quiet", o->quiet, "No progress bar");
  planes->callback([o, &exitCode] { exitCode = runPlanes(*o); });

  CLI::App* fit = segment->add_subcommand("fit", "Which shape a selection is: each type fitted, the best recommended");
  fit->add_option("packet", o->inputs, "The packet's PCF (room.pcf; --accept writes room.glf + room.slf)")
      ->required()
      ->expected(1);
  fit->add_option("--ids", o->ids, "The selection: a file of point ids, one per line (what select prints)");
  fit->add_option("--group", o->group, "The selection: a group of the packet's annotation (id or name)");
  fit->add_option("--accept", o->accept,
                  "best, plane, sphere, cylinder, cone or torus: that fit becomes a group of its inliers, saved");
  fit->add_flag("--json", o->json, "Print the fits as JSON");
  fit->add_flag("-q,--quiet", o->quiet, "No progress bar");
  fit->callback([o, &exitCode] { exitCode = runFit(*o); });
}

}  // namespace pcan::cli
