#pragma once
// The oracle annotator (issue 18): for each true object of a simulated room, largest first, it
// picks the action a person would take next, where a person would take it (the truth guides where
// it clicks and draws and when it stops, as a person sees the object), performs it through
// AnnotatorTools, and stops at an IoU of 0.95 (or a cap of actions); then a label key (or, with the
// thesis's tools, a new group named by hand). Which action comes next: every action the tool set
// has, aimed at the part still missing (or, to take points out, at the part that should not be
// there), is previewed and the one that raises the IoU most is performed (a person's judgement
// of which tool fits, taken as perfect; a region-grow drag released at its best threshold).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "annotator/annotator_tools.h"
#include "annotator/simulated_room.h"

namespace pcan::annotator {

struct OracleSettings {
  double goal = 0.95;   // IoU at which an object is done
  int maxActions = 10;  // selection actions an object may take before it is labelled as it is
};

struct ObjectRecord {
  std::string name, className;
  std::size_t points = 0;
  std::vector<ActionKind> actions;       // in order, the label last
  std::vector<double> iouAfter;          // the selection's IoU after each action
  int cost = 0;                          // actions, the label included (a named group counts 2)
  double iou = 0;                        // when labelled
  double finalIou = 0;                   // of its group at the end (later groups may take points from it)
  double missing = 0, extra = 0;         // shares of the object missed and of the selection not its own
  std::string extraFrom;                 // the object most of the extra points belong to
  std::uint32_t group = core::kNoGroup;  // the group its label made
  double seconds = 0;                    // the tools' compute time of its performed actions
};

struct RoomRecord {
  std::vector<ObjectRecord> objects;
  int roomActions = 0;                        // actions for the whole room rather than one object (plane detection)
  std::vector<std::pair<int, double>> curve;  // (actions so far, mIoU over every object) after each action
  double computeSeconds = 0, previewSeconds = 0;
  [[nodiscard]] double meanIou() const;  // of the final groups
  [[nodiscard]] int totalActions() const;
};

// Annotates every object of `room` with `tools` (made on room.document).
[[nodiscard]] core::Result<RoomRecord> annotateRoom(const SimulatedRoom& room, AnnotatorTools& tools,
                                                    const OracleSettings& settings = {});

// |a ∩ b| / |a ∪ b| of two sorted id lists (1 when both are empty).
[[nodiscard]] double iou(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b);

}  // namespace pcan::annotator
