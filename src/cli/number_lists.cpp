#include "cli/number_lists.h"

#include <charconv>
#include <cmath>

namespace pcan::cli {

bool parseNumberList(const std::string& text, std::span<double> out) {
  const char* at = text.data();
  const char* end = text.data() + text.size();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i > 0) {
      if (at == end || *at != ',') return false;
      ++at;
    }
    const auto [next, error] = std::from_chars(at, end, out[i]);
    if (error != std::errc() || !std::isfinite(out[i])) return false;
    at = next;
  }
  return at == end;
}

}  // namespace pcan::cli
