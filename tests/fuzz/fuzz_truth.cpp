// libFuzzer target: the simulation's truth.json reader (JSON parser included) on any bytes.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "simulation/truth_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::simulation::parseTruthJson(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  if (r.ok()) {
    for (const auto& s : r.value().scans) {
      if (s.rows == 0 || s.cols == 0) std::abort();  // the reader promises positive sizes
    }
  }
  return 0;
}
