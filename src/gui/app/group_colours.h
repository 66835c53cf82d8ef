#pragma once
// How the views colour groups: each in its own colour, or by its label, so that every "chair" is
// one colour (the label list's colour for it, else one derived from the label's name, the same in
// every session). Plain data, shared by the 3D view and the panoramas through the Session.

#include <map>
#include <string>

#include "annotation/group.h"
#include "core/vec.h"

namespace pcan::gui {

struct GroupColours {
  bool byLabel = false;
  std::map<std::string, core::Rgb8> labelColours;  // from a loaded label list

  // A group without a label keeps its own colour in either mode.
  [[nodiscard]] core::Rgb8 colourOf(const annotation::GroupAttributes& group) const;
};

}  // namespace pcan::gui
