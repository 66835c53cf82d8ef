// libFuzzer target: the label list reader (text and JSON) on any bytes.
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>

#include "io/annotation/label_list.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::parseLabelList(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.txt");
  if (!r.ok()) return 0;
  std::set<std::string> names;
  for (const auto& e : r.value()) {
    if (e.name.empty() || !names.insert(e.name).second) std::abort();  // the reader promises unique names
  }
  return 0;
}
