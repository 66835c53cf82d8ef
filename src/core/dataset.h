#pragma once
// Dataset: what a loaded file or set of files gives: the valid points, the panoramic maps they came
// from (none for unstructured clouds such as PLY), and a note of what the reader skipped.

#include <string>
#include <vector>

#include "core/panoramic_map.h"
#include "core/point_cloud.h"

namespace pcan::core {

struct Dataset {
  PointCloud cloud;
  std::vector<PanoramicMap> maps;
  // Human-readable notes about data the reader read past on purpose ("skipped 127229 faces").
  std::vector<std::string> notes;
  // Where it came from, for display: "ply ascii", "ply binary_little_endian", "ptx", "pcf".
  std::string sourceFormat;

  [[nodiscard]] Status validate() const;
  // Empties everything but keeps the arrays' memory for the next load.
  void clearKeepingCapacity();
};

}  // namespace pcan::core
