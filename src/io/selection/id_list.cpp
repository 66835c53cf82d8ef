#include "io/selection/id_list.h"

#include <algorithm>
#include <charconv>
#include <string>

#include "io/common/mapped_file.h"
#include "io/common/text_scan.h"

namespace pcan::io {

core::Result<std::vector<std::uint32_t>> parseIdList(std::string_view text, const std::string& name) {
  std::vector<std::uint32_t> ids;
  auto read = forEachLine(text, [&](std::string_view line, std::uint64_t number) -> core::Status {
    if (line.empty()) return {};
    std::uint32_t id = 0;
    const auto [stop, error] = std::from_chars(line.data(), line.data() + line.size(), id);
    if (error != std::errc() || stop != line.data() + line.size()) {
      std::string message = "'";  // appended piece by piece: GCC 12 warns (-Wrestrict) on a chain of +
      message += line;
      message += "' is not a point id";
      return core::makeLineError(core::ErrorCode::Malformed, std::move(message), name, number);
    }
    ids.push_back(id);
    return {};
  });
  if (!read) return read.error();
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

core::Result<std::vector<std::uint32_t>> readIdList(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return parseIdList(std::string_view(file.value().data(), file.value().size()), path);
}

}  // namespace pcan::io
