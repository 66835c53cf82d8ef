#pragma once
// Point id lists (`pcannotate select complete --ids FILE`): one whole number per line, what
// `pcannotate select` prints; blank lines and CRLF endings allowed. Errors name the file and line.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace pcan::io {

// The ids sorted ascending, duplicates removed. `name` appears in error messages.
[[nodiscard]] core::Result<std::vector<std::uint32_t>> parseIdList(std::string_view text, const std::string& name);
[[nodiscard]] core::Result<std::vector<std::uint32_t>> readIdList(const std::string& path);

}  // namespace pcan::io
