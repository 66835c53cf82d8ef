#pragma once
// DatasetSummary: the facts `pcannotate info` prints and the GUI's properties panel will show.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset.h"

namespace pcan::core {

struct ScanSummary {
  std::string name;
  std::uint32_t rows = 0, cols = 0;
  std::uint64_t validPixels = 0, invalidPixels = 0;
};

struct DatasetSummary {
  std::string format;
  std::uint64_t points = 0;
  std::vector<ScanSummary> scans;
  std::vector<std::string> properties;         // per-point attributes, PLY spelling ("x", "nx", "red", ...)
  std::array<double, 3> bboxMin{}, bboxMax{};  // original (global) coordinates
  std::array<double, 3> origin{};
  std::uint64_t memoryBytes = 0;
  std::vector<std::string> notes;
};

[[nodiscard]] DatasetSummary summarize(const Dataset& dataset);

}  // namespace pcan::core
