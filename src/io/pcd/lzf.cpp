#include "io/pcd/lzf.h"

#include <cstring>

namespace pcan::io {

std::optional<LzfFailure> lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                                        std::size_t outSize) {
  std::size_t ip = 0, op = 0;
  while (ip < inSize) {
    const std::size_t at = ip;
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run
      const std::size_t length = ctrl + 1;
      if (inSize - ip < length)
        return LzfFailure{"a literal run of " + std::to_string(length) + " bytes is cut off", at};
      if (outSize - op < length) return LzfFailure{"the data decompresses to more bytes than the header says", at};
      std::memcpy(out + op, in + ip, length);
      ip += length;
      op += length;
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip >= inSize) return LzfFailure{"a back reference's length is cut off", at};
      length += in[ip++];
    }
    length += 2;
    if (ip >= inSize) return LzfFailure{"a back reference's distance is cut off", at};
    const std::size_t distance = ((static_cast<std::size_t>(ctrl & 0x1f) << 8) | in[ip++]) + 1;
    if (distance > op) return LzfFailure{"a back reference points before the start of the data", at};
    if (outSize - op < length) return LzfFailure{"the data decompresses to more bytes than the header says", at};
    // Byte by byte: source and destination overlap when the distance is below the length.
    const std::uint8_t* from = out + op - distance;
    for (std::size_t k = 0; k < length; ++k) out[op + k] = from[k];
    op += length;
  }
  if (op != outSize) {
    return LzfFailure{
        "the data decompresses to " + std::to_string(op) + " bytes, the header says " + std::to_string(outSize),
        inSize};
  }
  return std::nullopt;
}

}  // namespace pcan::io
