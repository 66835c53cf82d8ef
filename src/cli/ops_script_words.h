#pragma once
// The words and arguments of one annotate-script line (docs/annotate.md): splitting a line into
// words, and the checked numbers the operations take. Each error is a message without a position;
// runOpsScript adds "file:line: ".

#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/primitive.h"
#include "core/vec.h"

namespace pcan::cli {

// One word of a line; `quoted` when any part of it was in double quotes (a quoted word is always a
// group name, never an id or a keyword: "42", "all").
struct ScriptWord {
  std::string text;
  bool quoted = false;
};

// Splits at spaces and tabs; "double quotes" keep spaces inside one word; '#' outside quotes starts
// a comment. A quote left open is an error: `create "a ball` -> `expected a closing '"', found the
// end of the line`.
[[nodiscard]] core::Result<std::vector<ScriptWord>> splitScriptLine(const std::string& line);

// A whole number from `min` to `max` (decimal digits only): `undo -3` -> "undo N: expected a whole
// number from 1 to 1000000, found '-3'" when `what` is "undo N".
[[nodiscard]] core::Result<std::uint64_t> parseCount(const std::string& text, std::uint64_t min, std::uint64_t max,
                                                     const std::string& what);

// "R,G,B", three whole numbers from 0 to 255.
[[nodiscard]] core::Result<core::Rgb8> parseColour(const std::string& text);

// A primitive of type `type` (plane, sphere, cylinder, cone, torus) from its GLF parameters
// "P1,P2,...", checked: every value finite and within +-1e9 (metres); radii positive; a cone's half
// angle between 0 and pi/2 radians (exclusive); normals and axes non-zero, scaled to unit length
// (a plane's d with its normal, so the plane stays where it was).
[[nodiscard]] core::Result<core::Primitive> parsePrimitive(const std::string& type, const std::string& parameters);

// Parameters as the script prints them: "1,2,3,0.5" (up to 9 significant digits).
[[nodiscard]] std::string formatParameters(const core::Primitive& primitive);

}  // namespace pcan::cli
