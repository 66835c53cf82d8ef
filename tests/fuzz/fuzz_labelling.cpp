// libFuzzer target: GLF then SLF from one input. The first 4 bytes give the GLF's length, the rest
// after it is the SLF, so both readers and their cross-checks are reached.
#include <cstdint>
#include <cstring>

#include "io/packet/labelling_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::uint32_t glfSize = 0;
  std::memcpy(&glfSize, data, 4);
  const char* bytes = reinterpret_cast<const char*>(data) + 4;
  size -= 4;
  if (glfSize > size) glfSize = static_cast<std::uint32_t>(size);
  auto l = pcan::io::readGlfBuffer(bytes, glfSize, "fuzz.glf");
  if (!l.ok()) return 0;
  auto s = pcan::io::applySlfBuffer(bytes + glfSize, size - glfSize, "fuzz.slf", l.value());
  if (s.ok()) (void)l.value().validate(l.value().pointGroup.size(), {});
  return 0;
}
