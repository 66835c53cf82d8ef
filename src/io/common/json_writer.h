#pragma once
// A tiny JSON emitter for pcannotate --json output and the simulation truth (values only; parsing is json_value.h).

#include <string>
#include <string_view>

namespace pcan::io {

// Quoted, escaped JSON string.
std::string jsonString(std::string_view text);
// Shortest text that reads back to the same double; non-finite values become null.
std::string jsonNumber(double value);

}  // namespace pcan::io
