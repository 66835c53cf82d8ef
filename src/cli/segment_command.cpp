// pcannotate segment planes IN... -o OUT.pcf: global plane detection (segmentation/) over the
// points in scope (by default those nobody labelled), each plane a group Plane_<k> with its plane
// primitive, written as the packet OUT.pcf with its annotation (OUT.glf + OUT.slf), all replaced
// together; an input packet's own annotation is kept and added to (OUT may be that packet).
// pcannotate segment fit PACKET --ids FILE|--group G [--accept TYPE]: each shape type fitted to a
// selection; the accepted one becomes G's shape in place, or a new group of the inliers (--ids).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "cli/annotated_input.h"
#include "cli/commands.h"
#include "cli/number_checks.h"
#include "cli/report.h"
#include "cli/terminal_progress.h"
#include "io/common/json_writer.h"
#include "document/dataset_loading.h"
#include "io/dataset_io.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"
#include "io/selection/id_list.h"
#include "segmentation/result_groups.h"
#include "segmentation/shape_fitting.h"

namespace pcan::cli {

namespace {

struct SegmentOptions {
  std::vector<std::string> inputs;
  std::string output, scope = "unlabelled";
  std::string ids, group, accept;  // segment fit
  std::string method = "ransac";
  double epsilon = 0, clusterEpsilon = 0, normalDeg = 25.84, probability = 0.05;
  std::size_t minPoints = 0;
  bool raw = false, json = false, quiet = false;
};

// Both commands need normals (estimated when the input has none), with progress on stderr.
document::LoadOptions loadWithNormals(TerminalProgress& progress) {
  document::LoadOptions load;
  load.progress = &progress;
  load.normals = document::NormalsOnLoad::WhenMissing;
  return load;
}

// The table says what the annotation holds after the change: each new group's own point count.
void print(const SegmentOptions& o, const segmentation::PlaneDetection& d, const annotation::Annotation& a,
           const segmentation::PlaneGroups& made) {
  if (o.json) {
    std::string s = "{\"coverage\":" + io::jsonNumber(d.coverage()) + ",\"epsilon\":" + io::jsonNumber(d.epsilonM) +
                    ",\"clusterEpsilon\":" + io::jsonNumber(d.clusterEpsilonM) +
                    ",\"refusedLocked\":" + std::to_string(made.refusedLocked) +
                    ",\"droppedPlanes\":" + std::to_string(made.droppedPlanes) + ",\"emptiedGroups\":[";
    for (std::size_t k = 0; k < made.emptied.size(); ++k) s += (k ? "," : "") + std::to_string(made.emptied[k]);
    s += "],\"planes\":[";
    for (std::size_t k = 0; k < made.groups.size(); ++k) {
      const segmentation::DetectedPlane& p = d.planes[made.planes[k]];
      const annotation::Group* g = a.group(made.groups[k]);
      s += k ? "," : "";
      s += "{\"group\":" + std::to_string(made.groups[k]) + ",\"name\":" + io::jsonString(g->attributes.name);
      s += ",\"points\":" + std::to_string(g->pointCount) + ",\"normal\":[" + io::jsonNumber(p.normal.x()) + ",";
      s += io::jsonNumber(p.normal.y()) + "," + io::jsonNumber(p.normal.z()) + "],\"d\":" + io::jsonNumber(p.offset);
      s += ",\"noise\":" + io::jsonNumber(p.noiseM) + "}";
    }
    s += "]}\n";
    std::fputs(s.c_str(), stdout);
    return;
  }
  std::printf("%-10s %10s %28s %12s %10s\n", "group", "points", "normal", "d (m)", "noise (m)");
  std::size_t grouped = 0;
  for (std::size_t k = 0; k < made.groups.size(); ++k) {
    const segmentation::DetectedPlane& p = d.planes[made.planes[k]];
    const annotation::Group* g = a.group(made.groups[k]);
    grouped += g->pointCount;
    std::printf("%-10s %10zu %9.5f %9.5f %9.5f %12.4f %10.4f\n", g->attributes.name.c_str(), g->pointCount,
                p.normal.x(), p.normal.y(), p.normal.z(), p.offset, p.noiseM);
  }
  std::printf("%zu planes made groups of %zu of the %zu points in scope (epsilon %.4f m, cluster epsilon %.4f m, at least %zu points)\n",
              made.groups.size(), grouped, d.considered, d.epsilonM, d.clusterEpsilonM, d.minPoints);
  if (made.refusedLocked > 0) std::printf("%zu points of the planes stayed in their locked groups\n", made.refusedLocked);
  if (made.droppedPlanes > 0) {
    std::printf("%zu planes left out: every point of theirs is locked or in a larger plane\n", made.droppedPlanes);
  }
  if (!made.emptied.empty()) {
    std::string names;
    for (std::uint32_t id : made.emptied) names += (names.empty() ? "" : ", ") + a.group(id)->attributes.name;
    std::printf("%zu earlier groups gave every point to the planes and are empty now: %s\n", made.emptied.size(),
                names.c_str());
  }
}

int runPlanes(const SegmentOptions& o) {
  static const std::map<std::string, segmentation::SegmentScope> scopes{
      {"unlabelled", segmentation::SegmentScope::Unlabelled},
      {"unlocked", segmentation::SegmentScope::AllButLocked},
      {"all", segmentation::SegmentScope::All},
      {"selected", segmentation::SegmentScope::SelectedGroups}};
  if (!scopes.contains(o.scope)) {
    std::fprintf(stderr, "pcannotate: --scope must be unlabelled, unlocked, all or selected, not '%s'\n", o.scope.c_str());
    return 2;
  }
  const segmentation::SegmentScope scope = scopes.at(o.scope);
  if (int refused = refuseBadOutput(o.output, o.inputs, {"a packet", "pcf", true})) return refused;
  TerminalProgress progress(o.quiet);
  auto loaded = openAnnotated(o.inputs, loadWithNormals(progress));
  if (!loaded) return reportError(loaded.error(), &progress);
  document::Document& l = *loaded.value();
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
  const core::Array<std::uint32_t> points = segmentation::pointsInScope(l.annotation(), scope);
  if (points.empty()) {
    progress.finish();
    std::fprintf(stderr, "pcannotate: no points in scope %s\n", o.scope.c_str());
    return 1;
  }
  auto detected = segmentation::detectPlanes(l.dataset().cloud, points, options, &progress);
  if (!detected) return reportError(detected.error(), &progress);
  auto made = segmentation::addPlaneGroups(l.annotation(), detected.value());
  if (!made) return reportError(made.error(), &progress);
  progress.report(1.0, "writing");
  const document::PacketPaths out = document::PacketPaths::of(o.output);
  io::StagedFileSet files;  // the packet and its annotation replace the old ones together
  files.nameRecordAfter(out.pcf);  // a crash between the renames is finished when it is next opened
  if (auto s = io::stagePacket(out.pcf, l.dataset(), files); !s) return reportError(s.error(), &progress);
  if (auto s = io::stageLabelling(out.glf, out.slf, l.annotation().toLabelling(), files); !s) {
    return reportError(s.error(), &progress);
  }
  if (auto s = files.commit(); !s) return reportError(s.error(), &progress);
  progress.finish();
  print(o, detected.value(), l.annotation(), made.value());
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
    s += r.whyNoRecommendation ? ",\"whyNoRecommendation\":" + io::jsonString(*r.whyNoRecommendation) : std::string();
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
  if (r.whyNoRecommendation) std::printf("no recommendation: %s\n", r.whyNoRecommendation->c_str());
}

// A group by id or by name; a name several groups share is refused with their ids.
core::Result<std::uint32_t> findGroup(const annotation::Annotation& a, const std::string& key, const std::string& glf) {
  std::vector<std::uint32_t> byName;
  for (const auto& [id, g] : a.groups()) {
    if (std::to_string(id) == key) return id;
    if (g.attributes.name == key) byName.push_back(id);
  }
  if (byName.size() == 1) return byName.front();
  if (byName.empty()) return core::makeError(core::ErrorCode::InvalidArgument, "has no group " + key, glf);
  std::string ids;
  for (std::uint32_t id : byName) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  return core::makeError(core::ErrorCode::InvalidArgument,
                         "groups " + ids + " are all named " + key + ": give the id", glf);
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
  auto s = openPacket(o.inputs[0], loadWithNormals(progress));
  if (!s) return reportError(s.error(), &progress);
  document::Document& doc = *s.value();
  std::vector<std::uint32_t> selection;
  std::optional<std::uint32_t> source;  // --group: the group fitted, which an accepted fit gets in place
  if (!o.ids.empty()) {
    auto ids = io::readIdList(o.ids);
    if (!ids) return reportError(ids.error(), &progress);
    selection = std::move(ids).value();
  } else {
    auto g = findGroup(doc.annotation(), o.group, doc.packet()->glf);
    if (!g) return reportError(g.error(), &progress);
    source = g.value();
    selection = doc.annotation().pointsOf(*source);
  }
  auto report = segmentation::fitShapes(doc.dataset().cloud, selection, {}, &progress);
  if (!report) return reportError(report.error(), &progress);
  progress.finish();
  printFits(o, report.value());
  if (o.accept.empty()) return 0;
  const auto type = o.accept == "best" ? report.value().recommended : std::optional(types.at(o.accept));
  if (!type) {
    std::fprintf(stderr, "pcannotate: no type to recommend, nothing accepted\n");
    return 1;
  }
  if (auto j = doc.startJournal(); !j) return reportError(j.error());
  std::uint32_t id = 0;
  if (source) {
    if (auto a = segmentation::acceptFitInPlace(doc.annotation(), *source, report.value(), *type); !a) {
      return reportError(a.error());
    }
    id = *source;
  } else {
    std::size_t refused = 0;
    auto made = segmentation::acceptFit(doc.annotation(), report.value(), *type, &refused);
    if (!made) return reportError(made.error());
    id = made.value();
    if (refused > 0) std::fprintf(stderr, "pcannotate: note: %zu inliers stayed in their locked groups\n", refused);
  }
  if (auto saved = doc.save(); !saved) return reportError(saved.error());
  if (!o.json) {
    const annotation::Group* g = doc.annotation().group(id);
    std::printf("accepted: group %u (%s%s%s) is a %s of %zu points, saved %s\n", id, g->attributes.name.c_str(),
                g->attributes.label.empty() ? "" : ", label ", g->attributes.label.c_str(),
                std::string(core::primitiveTypeName(*type)).c_str(), g->pointCount, doc.packet()->glf.c_str());
  }
  return 0;
}

}  // namespace

void addSegmentCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<SegmentOptions>();
  CLI::App* segment = app.add_subcommand("segment", "Shape detection");
  segment->require_subcommand(1);
  CLI::App* planes = segment->add_subcommand("planes", "Planes over the whole cloud, each a group with its plane");
  planes
      ->add_option("inputs", o->inputs,
                   "A scan (PLY, PTX: several make one dataset, E57, PCD, LAS, PTS, XYZ) or a PCF (its annotation is kept)")
      ->required();
  planes->add_option("-o,--output", o->output, "OUT.pcf: the packet, with OUT.glf + OUT.slf beside it")->required();
  planes->add_option("--epsilon", o->epsilon, "Distance to the plane, metres (1 % of the bounding box diagonal)")
      ->check(finiteAbove(0));
  planes->add_option("--cluster-epsilon", o->clusterEpsilon, "Largest gap in a plane, metres (1 % of the diagonal)")
      ->check(finiteAbove(0));
  planes->add_option("--normal-deg", o->normalDeg, "Largest angle between a point's normal and its plane's (25.84)")
      ->check(finiteBetween(0, 90));
  planes->add_option("--min-points", o->minPoints, "Fewest points of a plane (1 % of the points)")
      ->check(wholeNumberUpTo(4294967295u));
  planes->add_option("--probability", o->probability, "RANSAC's chance of missing the largest plane (0.05)")
      ->check(finiteBetween(0.0001, 0.9999));
  planes->add_option("--scope", o->scope, "unlabelled (default: points in no group or an unlocked unlabelled one), unlocked, all, selected");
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
  fit->add_option("--group", o->group, "The selection: a group of the packet's annotation (id or name); --accept gives it the shape in place");
  fit->add_option("--accept", o->accept,
                  "best, plane, sphere, cylinder, cone or torus: --group keeps its name, label and points and gets the shape; --ids makes a group of the inliers; saved");
  fit->add_flag("--json", o->json, "Print the fits as JSON");
  fit->add_flag("-q,--quiet", o->quiet, "No progress bar");
  fit->callback([o, &exitCode] { exitCode = runFit(*o); });
}

}  // namespace pcan::cli
