#include "io/text/column_layout.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace pcan::io {

namespace {

using core::ErrorCode;

const std::map<std::string, ColumnRole>& roleNames() {
  static const std::map<std::string, ColumnRole> names = {{"x", ColumnRole::X},
                                                          {"y", ColumnRole::Y},
                                                          {"z", ColumnRole::Z},
                                                          {"nx", ColumnRole::NX},
                                                          {"ny", ColumnRole::NY},
                                                          {"nz", ColumnRole::NZ},
                                                          {"normal_x", ColumnRole::NX},
                                                          {"normal_y", ColumnRole::NY},
                                                          {"normal_z", ColumnRole::NZ},
                                                          {"r", ColumnRole::Red},
                                                          {"g", ColumnRole::Green},
                                                          {"b", ColumnRole::Blue},
                                                          {"red", ColumnRole::Red},
                                                          {"green", ColumnRole::Green},
                                                          {"blue", ColumnRole::Blue},
                                                          {"a", ColumnRole::Alpha},
                                                          {"alpha", ColumnRole::Alpha},
                                                          {"i", ColumnRole::Intensity},
                                                          {"intensity", ColumnRole::Intensity},
                                                          {"skip", ColumnRole::Skip},
                                                          {"_", ColumnRole::Skip}};
  return names;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

const char* shortName(ColumnRole role) {
  switch (role) {
    case ColumnRole::X:
      return "x";
    case ColumnRole::Y:
      return "y";
    case ColumnRole::Z:
      return "z";
    case ColumnRole::NX:
      return "nx";
    case ColumnRole::NY:
      return "ny";
    case ColumnRole::NZ:
      return "nz";
    case ColumnRole::Red:
      return "r";
    case ColumnRole::Green:
      return "g";
    case ColumnRole::Blue:
      return "b";
    case ColumnRole::Alpha:
      return "a";
    case ColumnRole::Intensity:
      return "i";
    case ColumnRole::Skip:
      return "skip";
    case ColumnRole::Extra:
      return "";
  }
  return "";
}

ColumnLayout fromRoles(std::initializer_list<ColumnRole> roles) {
  ColumnLayout l;
  for (ColumnRole r : roles) {
    l.roles.push_back(r);
    l.names.emplace_back(shortName(r));
  }
  return l;
}

}  // namespace

bool ColumnLayout::has(ColumnRole role) const {
  return std::find(roles.begin(), roles.end(), role) != roles.end();
}

std::string ColumnLayout::describe() const {
  std::string out;
  for (std::size_t i = 0; i < roles.size(); ++i) out += (i ? "," : "") + names[i];
  return out;
}

core::Result<ColumnLayout> layoutFromNames(const std::vector<std::string>& names, const std::string& what) {
  ColumnLayout l;
  for (const std::string& raw : names) {
    const std::string name = lower(raw);
    const auto it = roleNames().find(name);
    const ColumnRole role = it == roleNames().end() ? ColumnRole::Extra : it->second;
    if (role != ColumnRole::Extra && role != ColumnRole::Skip && l.has(role)) {
      return core::makeError(ErrorCode::InvalidArgument, what + " names column '" + raw + "' twice");
    }
    l.roles.push_back(role);
    l.names.push_back(role == ColumnRole::Extra ? raw : shortName(role));
  }
  if (!l.has(ColumnRole::X) || !l.has(ColumnRole::Y) || !l.has(ColumnRole::Z)) {
    return core::makeError(ErrorCode::InvalidArgument, what + " must name x, y and z (it names " + l.describe() + ")");
  }
  const bool normals = l.has(ColumnRole::NX) + l.has(ColumnRole::NY) + l.has(ColumnRole::NZ);
  const bool allNormals = l.has(ColumnRole::NX) && l.has(ColumnRole::NY) && l.has(ColumnRole::NZ);
  const bool colours = l.has(ColumnRole::Red) || l.has(ColumnRole::Green) || l.has(ColumnRole::Blue);
  const bool allColours = l.has(ColumnRole::Red) && l.has(ColumnRole::Green) && l.has(ColumnRole::Blue);
  if ((normals && !allNormals) || (colours && !allColours)) {
    return core::makeError(ErrorCode::InvalidArgument,
                           what + " names only part of " + (normals && !allNormals ? "nx, ny, nz" : "r, g, b"));
  }
  return l;
}

core::Result<ColumnLayout> parseColumnList(const std::string& list) {
  std::vector<std::string> names;
  std::string current;
  for (char c : list + ",") {
    if (c == ',' || c == ' ' || c == '\t') {
      if (!current.empty()) names.push_back(current);
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  return layoutFromNames(names, "--columns");
}

ColumnLayout guessLayout(const std::vector<std::vector<double>>& sample) {
  using R = ColumnRole;
  const std::size_t n = sample.empty() ? 0 : sample.front().size();
  const auto all = [&](auto&& test) {
    return std::all_of(sample.begin(), sample.end(), [&](const std::vector<double>& row) { return test(row); });
  };
  const auto unit = [&](std::size_t c) {
    return all([&](const std::vector<double>& r) {
      return std::abs(std::sqrt(r[c] * r[c] + r[c + 1] * r[c + 1] + r[c + 2] * r[c + 2]) - 1.0) < 1e-3;
    });
  };
  const auto colour = [&](std::size_t c, std::size_t count) {
    return all([&](const std::vector<double>& r) {
      for (std::size_t k = c; k < c + count; ++k) {
        if (!(r[k] >= 0 && r[k] <= 65535)) return false;
      }
      return true;
    });
  };
  const auto constant = [&](std::size_t c) {
    return all([&](const std::vector<double>& r) { return r[c] == sample.front()[c]; });
  };
  switch (n) {
    case 3:
      return fromRoles({R::X, R::Y, R::Z});
    case 4:
      return fromRoles({R::X, R::Y, R::Z, R::Intensity});
    case 6:
      if (unit(3)) return fromRoles({R::X, R::Y, R::Z, R::NX, R::NY, R::NZ});
      if (colour(3, 3)) return fromRoles({R::X, R::Y, R::Z, R::Red, R::Green, R::Blue});
      break;
    case 7:
      if (colour(3, 4) && constant(6) && sample.size() > 1 && !constant(3)) {
        return fromRoles({R::X, R::Y, R::Z, R::Red, R::Green, R::Blue, R::Alpha});
      }
      if (colour(4, 3)) return fromRoles({R::X, R::Y, R::Z, R::Intensity, R::Red, R::Green, R::Blue});
      break;
    case 9:
      if (unit(6) && colour(3, 3)) return fromRoles({R::X, R::Y, R::Z, R::Red, R::Green, R::Blue, R::NX, R::NY, R::NZ});
      if (unit(3) && colour(6, 3)) return fromRoles({R::X, R::Y, R::Z, R::NX, R::NY, R::NZ, R::Red, R::Green, R::Blue});
      break;
    case 10:
      if (unit(7) && colour(4, 3)) {
        return fromRoles({R::X, R::Y, R::Z, R::Intensity, R::Red, R::Green, R::Blue, R::NX, R::NY, R::NZ});
      }
      break;
    default:
      break;
  }
  ColumnLayout l = fromRoles({R::X, R::Y, R::Z});
  for (std::size_t c = 3; c < n; ++c) {
    l.roles.push_back(R::Extra);
    l.names.push_back("column_" + std::to_string(c + 1));
  }
  return l;
}

}  // namespace pcan::io
