#pragma once
// Label lists (issue 5): the labels a project offers, loaded from a text or a JSON file
// (docs/formats.md, "Label list"). Text: one label a line, `NAME [#RRGGBB] [KEY]` (a name with
// spaces in double quotes; `#` after the name starts the colour, a single character is the
// hotkey); blank lines and lines starting with `//` are skipped. JSON: an array of
// {"name", "colour": [r, g, b], "hotkey": "k"} (colour and hotkey optional), or an object with
// such a "labels" array. Names must be unique and hotkeys too; errors name the file and the line
// (text) or byte (JSON).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/vec.h"

namespace pcan::io {

struct LabelEntry {
  std::string name;
  std::optional<core::Rgb8> colour;
  std::optional<char> hotkey;
  friend bool operator==(const LabelEntry&, const LabelEntry&) = default;
};

// JSON when the first non-blank byte is '[' or '{', text otherwise.
[[nodiscard]] core::Result<std::vector<LabelEntry>> parseLabelList(std::string_view text, const std::string& name);
[[nodiscard]] core::Result<std::vector<LabelEntry>> readLabelList(const std::string& path);

}  // namespace pcan::io
