#pragma once
// The selection tools of `pcannotate select` (issue 4) as one unit the command line uses twice:
// `select TOOL ... IN...` loads its input and prints the answer; a `select` line of an annotate
// script (annotate_command.cpp) runs the same tool with the same options on the loaded dataset.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset.h"
#include "core/error.h"
#include "document/index_cache.h"

namespace CLI {
class App;
}

namespace pcan::cli {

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

// A tool's answer: sorted point ids, and for the panorama tools the invalid pixels (row-major
// indices of map `map`) it took.
struct ToolSelection {
  std::vector<std::uint32_t> points;
  std::vector<std::uint32_t> invalidPixels;
  std::size_t map = 0;
};

// Registers every tool as a sub-command of `parent`, its options read into *options; `chosen` is
// called with the tool's name once its line is parsed. withInputs adds the input files and the
// output flags (the select command); a script line has neither.
void addSelectTools(CLI::App& parent, const std::shared_ptr<SelectOptions>& options, bool withInputs,
                    const std::function<void(const std::string&)>& chosen);

// What the tool needs loaded: normals (and curvature) or not.
[[nodiscard]] bool toolNeedsNormals(const std::string& tool, const SelectOptions& options);

// Runs `tool` on the indexes' dataset, with the indexes it needs (built on first use, then kept:
// a script's hundredth `select region` reuses the first one's hierarchy). A malformed option
// value is a usage error (code InvalidArgument, message starting "usage: "); bad input files and
// bad seeds are errors as usual.
[[nodiscard]] core::Result<ToolSelection> runTool(const std::string& tool, const SelectOptions& options,
                                                  document::IndexCache& indexes);

}  // namespace pcan::cli
