// libFuzzer target: the camera file reader (select frustum|lasso|brush|point) on any bytes.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "io/selection/camera_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = pcan::io::parseCameraJson(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
  if (r.ok() && !r.value().validate()) std::abort();  // the reader promises a usable camera
  return 0;
}
