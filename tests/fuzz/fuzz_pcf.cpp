// libFuzzer target: readPcfBuffer on any bytes.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/packet/pcf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> names;
  auto r = pcan::io::readPcfBuffer(reinterpret_cast<const char*>(data), size, "fuzz.pcf", names);
  if (r.ok() && !r.value().validate().ok()) std::abort();
  return 0;
}
