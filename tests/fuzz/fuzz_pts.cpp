// libFuzzer target: readPtsBuffer must return a value or an Error for any bytes, never
// crash, hang, leak or read out of bounds; a success must be a valid dataset.
#include <cstdint>
#include <cstdlib>

#include "io/text/text_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pcan::io::TextReadOptions options;
  options.dropInvalid = size > 0 && data[0] % 2 == 1;  // both ways of meeting a bad line
  auto r = pcan::io::readPtsBuffer(reinterpret_cast<const char*>(data), size, "fuzz.pts", options);
  if (r.ok() && !r.value().validate().ok()) std::abort();
  return 0;
}
