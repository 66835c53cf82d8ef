// libFuzzer target: readPmfBuffer on any bytes.
#include <cstdint>

#include "io/packet/pcf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::readPmfBuffer(reinterpret_cast<const char*>(data), size, "fuzz.pmf");
  (void)r;
  return 0;
}
