#pragma once
// Checks of numeric options, with messages a person reads at a glance: "--radius: 0 is not above 0
// (metres)" instead of CLI11's range to 1.79769e+308, and NaN, infinities, signs on unsigned
// counts and overflow refused rather than wrapped or clamped.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace pcan::cli {

// A finite number above `lowest` (or at least it, when `inclusive`).
[[nodiscard]] CLI::Validator finiteAbove(double lowest, bool inclusive = false);
// A finite number from `lowest` to `highest`, both included.
[[nodiscard]] CLI::Validator finiteBetween(double lowest, double highest);
// Any finite number.
[[nodiscard]] CLI::Validator finiteNumber();
// Digits only (no sign), at most `highest`.
[[nodiscard]] CLI::Validator wholeNumberUpTo(std::uint64_t highest);

}  // namespace pcan::cli
