#pragma once
// What an export writes (issue 5; thesis 5.4.3 and 6.2): the annotation's groups turned into
// numbered labels and instances, the form ML pipelines read.
//
// Rules: each label name gets a label id from 1, in name order; a group without a label exports
// as label "Unlabelled_<group id>". Groups without a primitive that share a label merge into one
// instance unless keepInstances (a wall of three selections is one wall); a group with a primitive
// is always its own instance. Instance ids count from 1 in the order of each instance's first
// group. Groups with no points and no pixels are left out unless recordEmptyGroups. Id 0 means
// "in no group", for labels and instances alike.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "annotation/annotation.h"

namespace pcan::annotation {

struct ExportOptions {
  bool keepInstances = false;
  bool recordEmptyGroups = false;
};

struct ExportedLabel {
  std::uint32_t id = 0;
  std::string name;
  core::Rgb8 colour;  // its first group's
};

struct ExportedInstance {
  std::uint32_t id = 0, label = 0;
  std::vector<std::uint32_t> groups;  // ascending
  std::optional<core::Primitive> primitive;
  std::size_t points = 0, invalidPixels = 0;
};

struct ExportPlan {
  std::vector<ExportedLabel> labels;        // by id, from 1
  std::vector<ExportedInstance> instances;  // by id, from 1
  std::map<std::uint32_t, std::uint32_t> instanceOfGroup;
  // Per point: its label id and instance id (0: none).
  [[nodiscard]] std::vector<std::uint32_t> pointInstances(const Annotation& annotation) const;
  [[nodiscard]] std::vector<std::uint32_t> pointLabels(const Annotation& annotation) const {
    return labelsOf(pointInstances(annotation));
  }
  // The label ids of per-point instance ids (pointInstances' answer), for callers that need both.
  [[nodiscard]] std::vector<std::uint32_t> labelsOf(std::span<const std::uint32_t> instances) const;
};

[[nodiscard]] ExportPlan planExport(const Annotation& annotation, const ExportOptions& options = {});

}  // namespace pcan::annotation
