#include "annotation/export_plan.h"

#include <map>

namespace pcan::annotation {

ExportPlan planExport(const Annotation& a, const ExportOptions& o) {
  ExportPlan plan;
  std::map<std::string, std::uint32_t> labelIds;   // by name
  std::map<std::string, core::Rgb8> labelColour;
  const auto labelOf = [](std::uint32_t id, const Group& g) {
    return g.attributes.label.empty() ? "Unlabelled_" + std::to_string(id) : g.attributes.label;
  };
  std::vector<std::uint32_t> kept;
  for (const auto& [id, g] : a.groups()) {
    if (!o.recordEmptyGroups && g.pointCount == 0 && g.invalidPixels.empty()) continue;
    kept.push_back(id);
    const std::string name = labelOf(id, g);
    labelColour.emplace(name, g.attributes.colour);  // the first group's colour
    labelIds.emplace(name, 0);
  }
  std::uint32_t nextLabel = 1;
  for (auto& [name, id] : labelIds) {
    id = nextLabel++;
    plan.labels.push_back({id, name, labelColour[name]});
  }
  std::map<std::uint32_t, std::uint32_t> mergedInstanceOfLabel;
  for (std::uint32_t id : kept) {
    const Group& g = a.groups().at(id);
    const std::uint32_t label = labelIds.at(labelOf(id, g));
    const bool merges = !o.keepInstances && !g.attributes.primitive;
    std::uint32_t instance = 0;
    if (merges) {
      if (const auto it = mergedInstanceOfLabel.find(label); it != mergedInstanceOfLabel.end()) instance = it->second;
    }
    if (instance == 0) {
      instance = static_cast<std::uint32_t>(plan.instances.size() + 1);
      plan.instances.push_back({instance, label, {}, g.attributes.primitive, 0, 0});
      if (merges) mergedInstanceOfLabel[label] = instance;
    }
    ExportedInstance& e = plan.instances[instance - 1];
    e.groups.push_back(id);
    e.points += g.pointCount;
    e.invalidPixels += g.invalidPixels.size();
    plan.instanceOfGroup[id] = instance;
  }
  return plan;
}

std::vector<std::uint32_t> ExportPlan::pointInstances(const Annotation& a) const {
  std::vector<std::uint32_t> out(a.pointCount(), 0);
  // Points come in runs of one group: one lookup a run.
  std::uint32_t lastGroup = core::kNoGroup, lastInstance = 0;
  const auto groups = a.pointGroups();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    if (groups[i] == core::kNoGroup) continue;
    if (groups[i] != lastGroup) {
      lastGroup = groups[i];
      const auto it = instanceOfGroup.find(lastGroup);
      lastInstance = it == instanceOfGroup.end() ? 0 : it->second;
    }
    out[i] = lastInstance;
  }
  return out;
}

std::vector<std::uint32_t> ExportPlan::labelsOf(std::span<const std::uint32_t> perPoint) const {
  std::vector<std::uint32_t> out(perPoint.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = perPoint[i] == 0 ? 0 : instances[perPoint[i] - 1].label;
  return out;
}

}  // namespace pcan::annotation
