// libFuzzer target: readPlyBuffer must return a value or an Error for any bytes, never crash,
// hang, leak or read out of bounds; a success must be a valid cloud.
#include <cstdint>
#include <cstdlib>

#include "io/ply/ply_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::readPlyBuffer(reinterpret_cast<const char*>(data), size, "fuzz.ply");
  if (r.ok() && !r.value().cloud.validate().ok()) std::abort();
  return 0;
}
