#include "cli/number_checks.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>

namespace pcan::cli {

namespace {

// Numbers as a person writes them: 0.05, 1e+06, never 300 digits.
std::string readable(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::optional<double> parseFinite(const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

CLI::Validator finiteAbove(double lowest, bool inclusive) {
  const std::string word = inclusive ? "at least " : "above ";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const auto v = parseFinite(text);
        if (!v) return "'" + text + "' is not a finite number";
        if (*v < lowest || (!inclusive && *v == lowest)) return text + " is not " + word + readable(lowest);
        return {};
      },
      "NUMBER " + std::string(inclusive ? ">= " : "> ") + readable(lowest));
}

CLI::Validator finiteBetween(double lowest, double highest) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const auto v = parseFinite(text);
        if (!v) return "'" + text + "' is not a finite number";
        if (*v < lowest || *v > highest) return text + " is not from " + readable(lowest) + " to " + readable(highest);
        return {};
      },
      "NUMBER in [" + readable(lowest) + ", " + readable(highest) + "]");
}

CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return parseFinite(text) ? std::string() : "'" + text + "' is not a finite number";
      },
      "NUMBER");
}

CLI::Validator wholeNumberUpTo(std::uint64_t highest) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || text.front() == '+' || error == std::errc::result_out_of_range || v > highest) {
          return text + " is not a whole number from 0 to " + std::to_string(highest);
        }
        if (error != std::errc() || end != text.data() + text.size()) return "'" + text + "' is not a whole number";
        return {};
      },
      "0.." + std::to_string(highest));
}

}  // namespace pcan::cli
