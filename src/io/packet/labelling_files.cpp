// GLF and SLF: docs/formats.md, "GLF" and "SLF".
#include "io/packet/labelling_files.h"

#include <map>
#include <set>
#include <unordered_map>

#include "io/common/atomic_file.h"
#include "io/common/byte_reader.h"
#include "io/common/mapped_file.h"
#include "io/packet/packet_format.h"
#include "io/packet/packet_writer_util.h"

namespace pcan::io {

using core::ErrorCode;
using namespace packet;

namespace {

constexpr std::size_t kMinGroupRecordBytes = 4 + 2 + 3 + 1 + 1 + 64 + 4;

core::Status writeGlf(const std::string& path, const core::Labelling& l) {
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.error();
  auto& out = w.value();
  core::Status s = writePreamble(out, kGlfMagic, kVersion);
  if (s) s = out.writeValue(static_cast<std::uint64_t>(l.pointGroup.size()));
  if (s) s = out.writeValue(static_cast<std::uint32_t>(l.groups.size()));
  for (const auto& g : l.groups) {
    if (s) s = out.writeValue(g.id);
    if (s) s = writeString(out, g.name);
    if (s) s = out.writeValue(g.colour);
    std::uint8_t flags = 0;
    if (g.isLocked) flags |= kGroupLocked;
    if (g.isVisible) flags |= kGroupVisible;
    if (g.isSelected) flags |= kGroupSelected;
    if (s) s = out.writeValue(flags);
    if (s)
      s = out.writeValue(static_cast<std::uint8_t>(g.primitive ? static_cast<std::uint8_t>(g.primitive->type) : 0));
    for (int k = 0; k < 8 && s; ++k)
      s = out.writeValue(g.primitive ? g.primitive->parameters[static_cast<std::size_t>(k)] : 0.0);
    if (s) s = out.writeValue(static_cast<std::uint32_t>(g.invalidPixels.size()));
    for (const auto& px : g.invalidPixels) {
      if (s) s = out.writeValue(px.map);
      if (s) s = out.writeValue(px.pixel);
    }
  }
  if (s) s = writeArray(out, l.pointGroup);
  if (!s) return s;
  return out.commit();
}

core::Status writeSlf(const std::string& path, const core::Labelling& l) {
  // Label table: distinct non-empty labels in order of first use.
  std::vector<std::string> labels;
  std::unordered_map<std::string, std::uint32_t> labelIds;
  std::unordered_map<std::uint32_t, std::uint32_t> groupLabel;
  for (const auto& g : l.groups) {
    std::uint32_t id = kNoLabel;
    if (!g.label.empty()) {
      auto [it, inserted] = labelIds.try_emplace(g.label, static_cast<std::uint32_t>(labels.size()));
      if (inserted) labels.push_back(g.label);
      id = it->second;
    }
    groupLabel[g.id] = id;
  }
  auto w = AtomicFileWriter::create(path);
  if (!w) return w.error();
  auto& out = w.value();
  core::Status s = writePreamble(out, kSlfMagic, kVersion);
  if (s) s = out.writeValue(static_cast<std::uint64_t>(l.pointGroup.size()));
  if (s) s = out.writeValue(static_cast<std::uint32_t>(labels.size()));
  for (const auto& name : labels) {
    if (s) s = writeString(out, name);
  }
  if (s) s = out.writeValue(static_cast<std::uint32_t>(l.groups.size()));
  for (const auto& g : l.groups) {
    if (s) s = out.writeValue(g.id);
    if (s) s = out.writeValue(groupLabel[g.id]);
  }
  core::Array<std::uint32_t> perPoint(l.pointGroup.size());
  for (std::size_t i = 0; i < perPoint.size(); ++i) {
    const std::uint32_t g = l.pointGroup[i];
    perPoint[i] = g == core::kNoGroup ? kNoLabel : groupLabel[g];
  }
  if (s) s = writeArray(out, perPoint);
  if (!s) return s;
  return out.commit();
}

}  // namespace

core::Result<core::Labelling> readGlfBuffer(const char* data, std::size_t size, const std::string& name) {
  ByteReader in(data, size, name);
  std::uint32_t version = 0;
  if (auto s = in.readPreamble(kGlfMagic, kVersion, version); !s) return s.error();
  core::Labelling l;
  std::uint64_t pointCount = 0;
  std::uint32_t groupCount = 0;
  core::Status s = in.read(pointCount, "point count");
  if (s) s = in.read(groupCount, "group count");
  if (s) s = in.require(groupCount, kMinGroupRecordBytes, "group records");
  for (std::uint32_t k = 0; k < groupCount && s; ++k) {
    core::GroupRecord g;
    std::uint8_t flags = 0, type = 0;
    s = in.read(g.id, "group id");
    if (s) s = in.readString(g.name, "group name");
    if (s) s = in.read(g.colour, "group colour");
    if (s) s = in.read(flags, "group flags");
    if (s && flags > 7)
      s = in.error(ErrorCode::Malformed,
                   "group " + std::to_string(g.id) + " has unknown flags " + std::to_string(flags));
    if (s) s = in.read(type, "primitive type");
    core::Primitive prim;
    for (int p = 0; p < 8 && s; ++p) s = in.read(prim.parameters[static_cast<std::size_t>(p)], "primitive parameters");
    if (s && type != 0) {
      auto t = core::primitiveTypeFromCode(type);
      if (!t) {
        s = in.error(ErrorCode::Malformed,
                     "group " + std::to_string(g.id) + " has unknown primitive type " + std::to_string(type));
      } else {
        prim.type = *t;
        g.primitive = prim;
      }
    }
    g.isLocked = flags & kGroupLocked;
    g.isVisible = flags & kGroupVisible;
    g.isSelected = flags & kGroupSelected;
    std::uint32_t pixels = 0;
    if (s) s = in.read(pixels, "invalid pixel count");
    if (s) s = in.require(pixels, 6, "invalid pixels");
    if (s) g.invalidPixels.resize(pixels);
    for (std::uint32_t p = 0; p < pixels && s; ++p) {
      s = in.read(g.invalidPixels[p].map, "invalid pixel map");
      if (s) s = in.read(g.invalidPixels[p].pixel, "invalid pixel index");
    }
    l.groups.push_back(std::move(g));
  }
  if (s) s = in.require(pointCount, 4, "per-point group ids");
  if (s && pointCount * 4 != in.remaining()) {
    s = in.error(ErrorCode::CountMismatch, "per-point group ids for " + std::to_string(pointCount) + " points take " +
                                               std::to_string(pointCount * 4) + " bytes but " +
                                               std::to_string(in.remaining()) + " remain");
  }
  if (s) {
    l.pointGroup.resize(static_cast<std::size_t>(pointCount));
    s = in.readArray(l.pointGroup.data(), pointCount, "per-point group ids");
  }
  if (!s) return s.error();
  // A point's group must be one of the file's own: the SLF would otherwise be blamed for it.
  const std::size_t base = in.offset() - static_cast<std::size_t>(pointCount) * 4;
  std::set<std::uint32_t> ids;
  for (const auto& g : l.groups) ids.insert(g.id);
  std::uint32_t known = core::kNoGroup;  // points come in runs of one group
  for (std::size_t i = 0; i < l.pointGroup.size(); ++i) {
    const std::uint32_t g = l.pointGroup[i];
    if (g == known) continue;
    if (ids.contains(g)) {
      known = g;
    } else if (g != core::kNoGroup) {
      return core::makeByteError(ErrorCode::InvalidValue,
                                 "point " + std::to_string(i) + " is in group " + std::to_string(g) +
                                     ", which the file does not define",
                                 name, base + i * 4);
    }
  }
  return l;
}

core::Status applySlfBuffer(const char* data, std::size_t size, const std::string& name, core::Labelling& l) {
  ByteReader in(data, size, name);
  std::uint32_t version = 0;
  if (auto s = in.readPreamble(kSlfMagic, kVersion, version); !s) return s;
  std::uint64_t pointCount = 0;
  std::uint32_t labelCount = 0, groupCount = 0;
  core::Status s = in.read(pointCount, "point count");
  if (s && pointCount != l.pointGroup.size()) {
    s = in.error(ErrorCode::CountMismatch, "SLF is for " + std::to_string(pointCount) + " points but the GLF has " +
                                               std::to_string(l.pointGroup.size()));
  }
  if (s) s = in.read(labelCount, "label count");
  if (s) s = in.require(labelCount, 2, "label names");
  std::vector<std::string> labels(s ? labelCount : 0);
  for (std::uint32_t k = 0; k < labelCount && s; ++k) s = in.readString(labels[k], "label name");
  if (s) s = in.read(groupCount, "group count");
  if (s && groupCount != l.groups.size()) {
    s = in.error(ErrorCode::CountMismatch, "SLF names " + std::to_string(groupCount) + " groups but the GLF has " +
                                               std::to_string(l.groups.size()));
  }
  if (s) s = in.require(groupCount, 8, "group labels");
  std::unordered_map<std::uint32_t, std::uint32_t> groupLabel;
  for (std::uint32_t k = 0; k < groupCount && s; ++k) {
    std::uint32_t groupId = 0, labelId = 0;
    s = in.read(groupId, "group id");
    if (s) s = in.read(labelId, "label id");
    if (s && groupId != l.groups[k].id) {
      s = in.error(ErrorCode::CountMismatch, "SLF group " + std::to_string(k) + " has id " + std::to_string(groupId) +
                                                 " but the GLF's has id " + std::to_string(l.groups[k].id));
    }
    if (s && labelId != kNoLabel && labelId >= labelCount) {
      s = in.error(ErrorCode::InvalidValue, "group " + std::to_string(groupId) + " has label id " +
                                                std::to_string(labelId) + " of " + std::to_string(labelCount));
    }
    if (s) {
      l.groups[k].label = labelId == kNoLabel ? std::string() : labels[labelId];
      groupLabel[groupId] = labelId;
    }
  }
  if (s && pointCount * 4 != in.remaining()) {
    s = in.error(ErrorCode::CountMismatch, "per-point label ids for " + std::to_string(pointCount) + " points take " +
                                               std::to_string(pointCount * 4) + " bytes but " +
                                               std::to_string(in.remaining()) + " remain");
  }
  if (!s) return s;
  // Per-point labels must agree with the labels of the points' groups.
  const std::size_t base = in.offset();
  for (std::size_t i = 0; i < l.pointGroup.size(); ++i) {
    std::uint32_t labelId = 0;
    std::memcpy(&labelId, data + base + i * 4, 4);
    const std::uint32_t g = l.pointGroup[i];
    const auto it = g == core::kNoGroup ? groupLabel.end() : groupLabel.find(g);
    const std::uint32_t expected = it == groupLabel.end() ? kNoLabel : it->second;
    if (labelId != expected) {
      return core::makeByteError(ErrorCode::InvalidValue,
                                 "point " + std::to_string(i) + " has label id " + std::to_string(labelId) +
                                     " but its group implies " + std::to_string(expected),
                                 name, base + i * 4);
    }
  }
  return {};
}

core::Status stageLabelling(const std::string& glfPath, const std::string& slfPath, const core::Labelling& labelling,
                            StagedFileSet& set) {
  // Errors name the files the user knows, not the staged ones.
  const auto named = [](core::Status s, const std::string& path) {
    if (s) return s;
    auto e = s.error();
    e.path = path;
    return core::Status(e);
  };
  if (auto s = named(writeGlf(set.stage(glfPath), labelling), glfPath); !s) return s;
  return named(writeSlf(set.stage(slfPath), labelling), slfPath);
}

core::Status writeLabelling(const std::string& glfPath, const std::string& slfPath, const core::Labelling& labelling) {
  StagedFileSet set;
  if (auto s = stageLabelling(glfPath, slfPath, labelling, set); !s) return s;
  return set.commit();
}

core::Result<core::Labelling> readLabelling(const std::string& glfPath, const std::string& slfPath,
                                            std::size_t pointCount, const std::vector<std::uint64_t>& mapPixelCounts) {
  auto glf = MappedFile::open(glfPath);
  if (!glf) return glf.error();
  auto l = readGlfBuffer(glf.value().data(), glf.value().size(), glfPath);
  if (!l) return l.error();
  auto slf = MappedFile::open(slfPath);
  if (!slf) return slf.error();
  if (auto s = applySlfBuffer(slf.value().data(), slf.value().size(), slfPath, l.value()); !s) return s.error();
  if (auto s = l.value().validate(pointCount, mapPixelCounts); !s) {
    auto e = s.error();
    e.path = glfPath;
    return e;
  }
  return l;
}

}  // namespace pcan::io
