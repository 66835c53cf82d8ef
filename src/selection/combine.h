#pragma once
// How a tool's result meets the current temporary selection (issue 4): replace it, add to it,
// subtract from it, or keep only what both hold (in the window: no key, Shift, Alt, Shift+Alt;
// gui/app/selection_tools.h). Both are sorted id lists without duplicates, and so is the answer.
// Linear in their sizes.

#include <cstdint>
#include <vector>

namespace pcan::selection {

enum class CombineMode { Replace, Add, Subtract, Intersect };

[[nodiscard]] std::vector<std::uint32_t> combine(const std::vector<std::uint32_t>& current,
                                                 const std::vector<std::uint32_t>& result, CombineMode mode);

}  // namespace pcan::selection
