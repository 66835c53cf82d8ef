#include "io/ply/ply_vertex_layout.h"

#include <algorithm>
#include <array>
#include <cctype>

namespace pcan::io::ply {

using core::ErrorCode;
using core::ScalarType;

namespace {

std::string lowerCase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Slot slotForName(const std::string& rawName) {
  struct Alias {
    const char* name;
    Slot slot;
  };
  static constexpr std::array<Alias, 26> kAliases{{
      {"x", Slot::X},
      {"y", Slot::Y},
      {"z", Slot::Z},
      {"nx", Slot::NormalX},
      {"ny", Slot::NormalY},
      {"nz", Slot::NormalZ},
      {"normal_x", Slot::NormalX},
      {"normal_y", Slot::NormalY},
      {"normal_z", Slot::NormalZ},
      {"red", Slot::Red},
      {"green", Slot::Green},
      {"blue", Slot::Blue},
      {"alpha", Slot::Alpha},
      {"r", Slot::Red},
      {"g", Slot::Green},
      {"b", Slot::Blue},
      {"a", Slot::Alpha},
      {"diffuse_red", Slot::Red},
      {"diffuse_green", Slot::Green},
      {"diffuse_blue", Slot::Blue},
      {"diffuse_alpha", Slot::Alpha},
      {"intensity", Slot::Intensity},
      {"scalar_intensity", Slot::Intensity},
      {"reflectance", Slot::Intensity},
      {"curvature", Slot::Curvature},
      {"scalar_curvature", Slot::Curvature},
  }};
  const std::string name = lowerCase(rawName);
  for (const auto& alias : kAliases) {
    if (name == alias.name) return alias.slot;
  }
  return Slot::Extra;
}

}  // namespace

core::Result<VertexLayout> mapVertexProperties(const Element& vertex, core::PointCloud& cloud,
                                               const std::string& path) {
  VertexLayout layout;
  std::array<bool, static_cast<int>(Slot::Skip) + 1> seen{};
  std::size_t offset = 0;
  for (const auto& prop : vertex.properties) {
    Column column;
    column.name = prop.name;
    column.type = prop.type;
    column.isList = prop.isList;
    column.listCountType = prop.listCountType;
    column.byteOffset = offset;
    offset += core::scalarSize(prop.type);
    Slot slot = prop.isList ? Slot::Skip : slotForName(prop.name);
    // A second spelling of a slot already filled ("r" after "red") is kept as an extra field.
    if (slot != Slot::Extra && slot != Slot::Skip && seen[static_cast<int>(slot)]) slot = Slot::Extra;
    if (slot != Slot::Extra && slot != Slot::Skip) seen[static_cast<int>(slot)] = true;
    if (slot == Slot::Extra) {
      column.extraIndex = static_cast<int>(cloud.extraFields.size());
      core::ExtraField field;
      field.name = prop.name;
      field.sourceType = prop.type;
      cloud.extraFields.push_back(std::move(field));
    }
    if ((slot == Slot::X || slot == Slot::Y || slot == Slot::Z) &&
        (prop.type == ScalarType::Float64 || prop.type == ScalarType::Int32 || prop.type == ScalarType::UInt32)) {
      layout.coordinatesNeedOrigin = true;
    }
    column.slot = slot;
    layout.columns.push_back(column);
  }
  for (Slot s : {Slot::X, Slot::Y, Slot::Z}) {
    if (!seen[static_cast<int>(s)]) {
      std::string present;
      for (const auto& prop : vertex.properties) present += (present.empty() ? "" : ", ") + prop.name;
      const char* axis = s == Slot::X ? "x" : (s == Slot::Y ? "y" : "z");
      return core::makeLineError(ErrorCode::Malformed,
                                 std::string("element 'vertex' has no scalar property '") + axis +
                                     "' (it has: " + (present.empty() ? "none" : present) + ")",
                                 path, vertex.headerLine);
    }
  }
  return layout;
}

void allocateVertexArrays(const VertexLayout& layout, core::PointCloud& cloud, std::size_t count) {
  int normals = 0, colours = 0;
  bool alpha = false, intensity = false, curvature = false;
  for (const auto& c : layout.columns) {
    normals += c.slot == Slot::NormalX || c.slot == Slot::NormalY || c.slot == Slot::NormalZ;
    colours += c.slot == Slot::Red || c.slot == Slot::Green || c.slot == Slot::Blue;
    alpha |= c.slot == Slot::Alpha;
    intensity |= c.slot == Slot::Intensity;
    curvature |= c.slot == Slot::Curvature;
  }
  cloud.positions.resize(count);
  // Absent components of a partly present attribute (only nx, ny) stay zero; complete ones are
  // left uninitialised because the parser writes every entry.
  if (normals == 3) cloud.normals.resize(count);
  if (normals > 0 && normals < 3) cloud.normals.assign(count, core::Vec3f{0, 0, 0});
  if (colours == 3) cloud.colours.resize(count);
  if (colours > 0 && colours < 3) cloud.colours.assign(count, core::Rgb8{0, 0, 0});
  if (alpha) cloud.alpha.resize(count);
  if (intensity) cloud.intensity.resize(count);
  if (curvature) cloud.curvature.resize(count);
  for (auto& field : cloud.extraFields) field.values.resize(count);
}

}  // namespace pcan::io::ply
