// libFuzzer target: readE57Buffer must return a value or an Error for any bytes, never crash,
// hang, leak or read out of bounds; a success must be a valid dataset. An input whose first byte
// is even gets its pages' checksums made right first, so the fuzzer reaches past them into the
// XML and the compressed vectors.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "io/e57/e57_pages.h"
#include "io/e57/e57_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace e57 = pcan::io::e57;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size > 0 && data[0] % 2 == 0) {
    for (std::size_t page = 0; (page + 1) * e57::kPageBytes <= size; ++page) {
      std::uint8_t* p = bytes.data() + page * e57::kPageBytes;
      const std::uint32_t crc = e57::crc32c(p, e57::kPageData);
      for (int k = 0; k < 4; ++k) p[e57::kPageData + k] = static_cast<std::uint8_t>(crc >> (24 - 8 * k));
    }
  }
  auto r = pcan::io::readE57Buffer(reinterpret_cast<const char*>(bytes.data()), bytes.size(), "fuzz.e57");
  if (r.ok() && !r.value().validate().ok()) std::abort();
  return 0;
}
