// libFuzzer target: readLasBuffer must return a value or an Error for any bytes, never crash,
// hang, leak or read out of bounds; a success must be a valid dataset.
#include <cstdint>
#include <cstdlib>

#include "io/las/las_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::readLasBuffer(reinterpret_cast<const char*>(data), size, "fuzz.las");
  if (r.ok() && !r.value().validate().ok()) std::abort();
  return 0;
}
