#include "io/annotation/change_codec.h"

#include <algorithm>
#include <cstring>

namespace pcan::io {

namespace {

void putBytes(ChangeBytes& out, const void* data, std::size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  out.insert(out.end(), bytes, bytes + size);
}

template <typename T>
void put(ChangeBytes& out, const T& value) {
  putBytes(out, &value, sizeof(T));
}

void putString(ChangeBytes& out, const std::string& text) {
  const auto size = static_cast<std::uint16_t>(std::min<std::size_t>(text.size(), 0xFFFF));
  put(out, size);
  putBytes(out, text.data(), size);
}

template <typename A>
void putArray(ChangeBytes& out, const A& values) {
  put(out, static_cast<std::uint64_t>(values.size()));
  putBytes(out, values.data(), values.size() * sizeof(values[0]));
}

enum AttributeFlags : std::uint8_t { kLocked = 1, kVisible = 2, kSelected = 4, kPrimitive = 8 };

void putAttributes(ChangeBytes& out, const annotation::GroupAttributes& a) {
  putString(out, a.name);
  putString(out, a.label);
  put(out, a.colour);
  put(out, static_cast<std::uint8_t>((a.locked ? kLocked : 0) | (a.visible ? kVisible : 0) |
                                     (a.selected ? kSelected : 0) | (a.primitive ? kPrimitive : 0)));
  if (a.primitive) {
    put(out, static_cast<std::uint8_t>(a.primitive->type));
    put(out, a.primitive->parameters);
  }
}

core::Status getAttributes(ByteReader& in, annotation::GroupAttributes& a) {
  std::uint8_t flags = 0;
  if (auto s = in.readString(a.name, "group name"); !s) return s;
  if (auto s = in.readString(a.label, "group label"); !s) return s;
  if (auto s = in.read(a.colour, "group colour"); !s) return s;
  if (auto s = in.read(flags, "group flags"); !s) return s;
  if (flags & ~(kLocked | kVisible | kSelected | kPrimitive)) return in.error(core::ErrorCode::Malformed, "unknown group flags");
  a.locked = flags & kLocked;
  a.visible = flags & kVisible;
  a.selected = flags & kSelected;
  a.primitive.reset();
  if (flags & kPrimitive) {
    std::uint8_t code = 0;
    core::Primitive p;
    if (auto s = in.read(code, "primitive type"); !s) return s;
    const auto type = core::primitiveTypeFromCode(code);
    if (!type) return in.error(core::ErrorCode::Malformed, "unknown primitive type " + std::to_string(code));
    p.type = *type;
    if (auto s = in.read(p.parameters, "primitive parameters"); !s) return s;
    a.primitive = p;
  }
  return {};
}

template <typename A>
core::Status getArray(ByteReader& in, A& values, const char* what) {
  std::uint64_t count = 0;
  if (auto s = in.read(count, what); !s) return s;
  if (auto s = in.require(count, sizeof(values[0]), what); !s) return s;
  values.resize(static_cast<std::size_t>(count));
  return in.readArray(values.data(), count, what);
}

}  // namespace

void encodeChange(const annotation::Change& c, bool forward, ChangeBytes& out) {
  // Backward is the bytes of annotation::inverted(c), written without copying its arrays.
  out.reserve(out.size() + 64 + c.description.size() + 12 * c.points.size() + 128 * c.groups.size());
  putString(out, forward ? c.description : "undo " + c.description);
  put(out, forward ? c.nextIdBefore : c.nextIdAfter);
  put(out, forward ? c.nextIdAfter : c.nextIdBefore);
  put(out, static_cast<std::uint32_t>(c.groups.size()));
  for (const annotation::GroupEdit& e : c.groups) {
    const auto& before = forward ? e.before : e.after;
    const auto& after = forward ? e.after : e.before;
    put(out, e.id);
    put(out, static_cast<std::uint8_t>((before ? 1 : 0) | (after ? 2 : 0)));
    if (before) putAttributes(out, *before);
    if (after) putAttributes(out, *after);
  }
  putArray(out, c.points);
  putArray(out, forward ? c.before : c.after);
  putArray(out, forward ? c.after : c.before);
  put(out, static_cast<std::uint32_t>(c.pixels.size()));
  const auto putPixels = [&](const annotation::PixelEdit& e) {
    put(out, e.group);
    put(out, static_cast<std::uint8_t>(e.added == forward ? 1 : 0));
    put(out, static_cast<std::uint64_t>(e.pixels.size()));
    for (const core::InvalidPixelRef& p : e.pixels) {
      put(out, p.map);
      put(out, p.pixel);
    }
  };
  if (forward) {
    std::for_each(c.pixels.begin(), c.pixels.end(), putPixels);
  } else {
    std::for_each(c.pixels.rbegin(), c.pixels.rend(), putPixels);
  }
}

core::Status decodeChange(ByteReader& in, annotation::Change& c) {
  c = {};
  std::uint32_t groups = 0, pixelEdits = 0;
  if (auto s = in.readString(c.description, "description"); !s) return s;
  if (auto s = in.read(c.nextIdBefore, "next group id"); !s) return s;
  if (auto s = in.read(c.nextIdAfter, "next group id"); !s) return s;
  if (auto s = in.read(groups, "group edit count"); !s) return s;
  if (auto s = in.require(groups, 5, "group edits"); !s) return s;  // at least id + flags each
  c.groups.resize(groups);
  for (annotation::GroupEdit& e : c.groups) {
    std::uint8_t which = 0;
    if (auto s = in.read(e.id, "group id"); !s) return s;
    if (auto s = in.read(which, "group edit flags"); !s) return s;
    if (which > 3) return in.error(core::ErrorCode::Malformed, "unknown group edit flags");
    if (which & 1) {
      e.before.emplace();
      if (auto s = getAttributes(in, *e.before); !s) return s;
    }
    if (which & 2) {
      e.after.emplace();
      if (auto s = getAttributes(in, *e.after); !s) return s;
    }
  }
  if (auto s = getArray(in, c.points, "points"); !s) return s;
  if (auto s = getArray(in, c.before, "points' groups before"); !s) return s;
  if (auto s = getArray(in, c.after, "points' groups after"); !s) return s;
  if (c.before.size() != c.points.size() || c.after.size() != c.points.size()) {
    return in.error(core::ErrorCode::CountMismatch, "the point lists differ in length");
  }
  if (auto s = in.read(pixelEdits, "pixel edit count"); !s) return s;
  if (auto s = in.require(pixelEdits, 13, "pixel edits"); !s) return s;
  c.pixels.resize(pixelEdits);
  for (annotation::PixelEdit& e : c.pixels) {
    std::uint8_t added = 0;
    std::uint64_t count = 0;
    if (auto s = in.read(e.group, "pixel edit group"); !s) return s;
    if (auto s = in.read(added, "pixel edit kind"); !s) return s;
    if (added > 1) return in.error(core::ErrorCode::Malformed, "unknown pixel edit kind");
    e.added = added == 1;
    if (auto s = in.read(count, "pixel count"); !s) return s;
    if (auto s = in.require(count, 6, "pixels"); !s) return s;
    e.pixels.resize(static_cast<std::size_t>(count));
    for (core::InvalidPixelRef& p : e.pixels) {
      if (auto s = in.read(p.map, "pixel map"); !s) return s;
      if (auto s = in.read(p.pixel, "pixel"); !s) return s;
    }
  }
  return {};
}

}  // namespace pcan::io
