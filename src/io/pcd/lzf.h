#pragma once
// LZF decompression (Marc Lehmann's liblzf format), as PCD's binary_compressed body uses it: a
// control byte below 32 copies that many plus one literal bytes; above, its top three bits are a
// back reference's length minus two (7: a byte follows with more), its low five bits and the next
// byte how far back, minus one. Written from the format's rules; every read and copy is checked.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace pcan::io {

// Decompresses [in, in + inSize) into out, which holds exactly outSize bytes. Empty on success;
// otherwise what went wrong and the offset into the input where it did.
struct LzfFailure {
  std::string message;
  std::size_t inputOffset = 0;
};
[[nodiscard]] std::optional<LzfFailure> lzfDecompress(const std::uint8_t* in, std::size_t inSize, std::uint8_t* out,
                                                      std::size_t outSize);

}  // namespace pcan::io
