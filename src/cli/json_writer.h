#pragma once
// A tiny JSON emitter for pcannotate's --json output (values only; no parsing).

#include <string>
#include <string_view>

namespace pcan::cli {

// Quoted, escaped JSON string.
std::string jsonString(std::string_view text);
// Shortest text that reads back to the same double; non-finite values become null.
std::string jsonNumber(double value);

}  // namespace pcan::cli
