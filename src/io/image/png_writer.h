#pragma once
// PNG files (8-bit RGB, zlib-compressed, written atomically): snapshots of a view for the docs and
// for tests (`pcannotate render`).

#include <cstdint>
#include <span>
#include <string>

#include "core/error.h"

namespace pcan::io {

// `rgb`: width * height * 3 bytes, row by row from the top.
[[nodiscard]] core::Status writePng(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

}  // namespace pcan::io
