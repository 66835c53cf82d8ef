// libFuzzer target: readPtxBuffer on any bytes; a success must be a consistent dataset.
#include <cstdint>
#include <cstdlib>

#include "io/ptx/ptx_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::readPtxBuffer(reinterpret_cast<const char*>(data), size, "fuzz.ptx");
  if (r.ok() && !r.value().validate().ok()) std::abort();
  return 0;
}
