#include "cli/ops_script_words.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "cli/number_lists.h"

namespace pcan::cli {

namespace {

core::Error wrong(const std::string& message) {
  return core::makeError(core::ErrorCode::InvalidArgument, message);
}

// The comma-separated pieces of `text` as written, for messages that quote what the user typed.
std::vector<std::string> pieces(const std::string& text) {
  std::vector<std::string> out(1);
  for (char c : text) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// The parameters of each type, named as docs/formats.md's GLF table names them.
const std::map<std::string, std::pair<core::PrimitiveType, std::string>>& primitiveTypes() {
  static const std::map<std::string, std::pair<core::PrimitiveType, std::string>> types{
      {"plane", {core::PrimitiveType::Plane, "n.x,n.y,n.z,d"}},
      {"sphere", {core::PrimitiveType::Sphere, "c.x,c.y,c.z,r"}},
      {"cylinder", {core::PrimitiveType::Cylinder, "p.x,p.y,p.z,a.x,a.y,a.z,r"}},
      {"cone", {core::PrimitiveType::Cone, "apex.x,apex.y,apex.z,a.x,a.y,a.z,half-angle"}},
      {"torus", {core::PrimitiveType::Torus, "c.x,c.y,c.z,a.x,a.y,a.z,minor-r,major-r"}}};
  return types;
}

// Scales the vector at parameters[at..at+2] to unit length, and `alsoAt` (a plane's d) with it.
core::Status makeUnit(core::Primitive& p, std::size_t at, const std::string& what, int alsoAt = -1) {
  auto& v = p.parameters;
  const double length = std::hypot(v[at], std::hypot(v[at + 1], v[at + 2]));
  if (length < 1e-9) return wrong("a " + what + " cannot be zero (length at least 1e-9)");
  for (std::size_t i = at; i < at + 3; ++i) v[i] /= length;
  if (alsoAt >= 0) v[static_cast<std::size_t>(alsoAt)] /= length;
  return {};
}

core::Status checkPositive(const core::Primitive& p, std::size_t at, const std::string& what,
                           const std::vector<std::string>& typed) {
  if (p.parameters[at] > 0) return {};
  return wrong(what + " must be positive, found " + typed[at]);
}

// The rules of each type beyond "finite numbers"; normals and axes become unit vectors.
core::Status checkShape(core::Primitive& p, const std::string& type, const std::vector<std::string>& typed) {
  switch (p.type) {
    case core::PrimitiveType::Plane:
      return makeUnit(p, 0, "plane's normal", 3);
    case core::PrimitiveType::Sphere:
      return checkPositive(p, 3, "a sphere's radius", typed);
    case core::PrimitiveType::Cylinder:
      if (auto s = makeUnit(p, 3, "cylinder's axis"); !s) return s;
      return checkPositive(p, 6, "a cylinder's radius", typed);
    case core::PrimitiveType::Cone:
      if (auto s = makeUnit(p, 3, "cone's axis"); !s) return s;
      if (p.parameters[6] <= 0 || p.parameters[6] >= std::numbers::pi / 2) {
        return wrong("a cone's half angle is in radians, above 0 and below pi/2 (1.5708), found " + typed[6]);
      }
      return {};
    case core::PrimitiveType::Torus:
      if (auto s = makeUnit(p, 3, "torus's axis"); !s) return s;
      if (auto s = checkPositive(p, 6, "a torus's minor radius", typed); !s) return s;
      return checkPositive(p, 7, "a torus's major radius", typed);
  }
  return wrong("unknown primitive type " + type);
}

}  // namespace

core::Result<std::vector<ScriptWord>> splitScriptLine(const std::string& line) {
  std::vector<ScriptWord> out;
  ScriptWord current;
  bool inQuotes = false, any = false;
  for (char c : line) {
    if (c == '"') {
      inQuotes = !inQuotes;
      current.quoted = any = true;
    } else if (!inQuotes && c == '#') {
      break;
    } else if (!inQuotes && (c == ' ' || c == '\t' || c == '\r')) {
      if (any) out.push_back(std::move(current));
      current = {};
      any = false;
    } else {
      current.text += c;
      any = true;
    }
  }
  if (inQuotes) return wrong("expected a closing '\"', found the end of the line");
  if (any) out.push_back(std::move(current));
  return out;
}

core::Result<std::uint64_t> parseCount(const std::string& text, std::uint64_t min, std::uint64_t max,
                                       const std::string& what) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [next, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || next != end || value < min || value > max) {
    return wrong(what + ": expected a whole number from " + std::to_string(min) + " to " + std::to_string(max) +
                 ", found '" + text + "'");
  }
  return value;
}

core::Result<core::Rgb8> parseColour(const std::string& text) {
  const std::vector<std::string> typed = pieces(text);
  std::array<std::uint8_t, 3> rgb{};
  bool ok = typed.size() == rgb.size();
  for (std::size_t i = 0; ok && i < rgb.size(); ++i) {
    const auto c = parseCount(typed[i], 0, 255, "colour");
    ok = c.ok();
    if (ok) rgb[i] = static_cast<std::uint8_t>(c.value());
  }
  if (!ok) return wrong("recolour: expected R,G,B, three whole numbers from 0 to 255, found '" + text + "'");
  return core::Rgb8{rgb[0], rgb[1], rgb[2]};
}

core::Result<core::Primitive> parsePrimitive(const std::string& type, const std::string& parameters) {
  const auto known = primitiveTypes().find(type);
  if (known == primitiveTypes().end()) {
    return wrong("unknown primitive type '" + type + "'; known types: plane, sphere, cylinder, cone, torus (or none)");
  }
  core::Primitive p;
  p.type = known->second.first;
  const auto count = static_cast<std::size_t>(core::primitiveParameterCount(p.type));
  if (!parseNumberList(parameters, std::span<double>(p.parameters.data(), count))) {
    return wrong("a " + type + " takes " + std::to_string(count) + " finite numbers separated by commas (" +
                 known->second.second + "), found '" + parameters + "'");
  }
  const std::vector<std::string> typed = pieces(parameters);
  for (std::size_t i = 0; i < count; ++i) {
    if (std::abs(p.parameters[i]) > 1e9) {
      return wrong("a primitive's parameters are from -1e9 to 1e9 (metres, radians), found " + typed[i]);
    }
  }
  if (auto s = checkShape(p, type, typed); !s) return s.error();
  return p;
}

std::string formatParameters(const core::Primitive& primitive) {
  std::string out;
  for (int i = 0; i < core::primitiveParameterCount(primitive.type); ++i) {
    std::array<char, 32> buf{};
    std::snprintf(buf.data(), buf.size(), "%.9g", primitive.parameters[static_cast<std::size_t>(i)]);
    if (i > 0) out += ',';
    out += buf.data();
  }
  return out;
}

}  // namespace pcan::cli
