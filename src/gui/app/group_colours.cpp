#include "gui/app/group_colours.h"

#include "annotation/annotation.h"

namespace pcan::gui {

core::Rgb8 GroupColours::colourOf(const annotation::GroupAttributes& group) const {
  if (!byLabel || group.label.empty()) return group.colour;
  if (const auto it = labelColours.find(group.label); it != labelColours.end()) return it->second;
  // FNV-1a of the name picks a colour of the groups' palette: stable across sessions and machines.
  std::uint32_t h = 2166136261u;
  for (unsigned char c : group.label) h = (h ^ c) * 16777619u;
  return annotation::defaultColour(h % 4096 + 1);
}

}  // namespace pcan::gui
