// libFuzzer target: the point id list reader (select complete --ids) on any bytes.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "io/selection/id_list.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::parseIdList(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.txt");
  if (r.ok() && std::adjacent_find(r.value().begin(), r.value().end(), [](auto a, auto b) { return a >= b; }) !=
                    r.value().end()) {
    std::abort();  // the reader promises sorted, distinct ids
  }
  return 0;
}
