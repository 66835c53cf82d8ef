#include "document/temporary_selection.h"

#include <algorithm>
#include <iterator>

#include "annotation/group.h"

namespace pcan::document {

namespace {

std::vector<core::InvalidPixelRef> combinePixels(const std::vector<core::InvalidPixelRef>& a,
                                                 const std::vector<core::InvalidPixelRef>& b,
                                                 selection::CombineMode mode) {
  using annotation::pixelBefore;
  std::vector<core::InvalidPixelRef> out;
  switch (mode) {
    case selection::CombineMode::Replace:
      return b;
    case selection::CombineMode::Add:
      std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), pixelBefore);
      break;
    case selection::CombineMode::Subtract:
      std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), pixelBefore);
      break;
    case selection::CombineMode::Intersect:
      std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out), pixelBefore);
      break;
  }
  return out;
}

}  // namespace

TemporarySelection combine(const TemporarySelection& current, const TemporarySelection& result,
                           selection::CombineMode mode) {
  return {selection::combine(current.points, result.points, mode), combinePixels(current.pixels, result.pixels, mode)};
}

}  // namespace pcan::document
