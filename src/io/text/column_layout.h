#pragma once
// What each column of a text point file holds (XYZ, TXT, CSV, PTS): docs/formats.md, "XYZ".
// Given by the user (`--columns x,y,z,r,g,b`) or guessed from the first lines' values.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace pcan::io {

enum class ColumnRole : std::uint8_t { X, Y, Z, NX, NY, NZ, Red, Green, Blue, Alpha, Intensity, Skip, Extra };

struct ColumnLayout {
  std::vector<ColumnRole> roles;
  std::vector<std::string> names;  // each column's name (an extra field's, or the role's)

  [[nodiscard]] std::size_t size() const { return roles.size(); }
  [[nodiscard]] bool has(ColumnRole role) const;
  // "x,y,z,r,g,b": the form --columns takes.
  [[nodiscard]] std::string describe() const;
};

// From names (case-insensitive): x y z; nx ny nz (normal_x ...); r g b a (red green blue alpha);
// i (intensity); skip or _ (ignored); any other name an extra field of that name. Needs x, y, z
// once each; `what` names the source in errors ("--columns", "the header line").
[[nodiscard]] core::Result<ColumnLayout> layoutFromNames(const std::vector<std::string>& names,
                                                         const std::string& what);
// "x,y,z,r,g,b" (commas or blanks between).
[[nodiscard]] core::Result<ColumnLayout> parseColumnList(const std::string& list);

// From the first lines' values (rows of equal length): 3 x y z; 4 x y z i; 6 x y z and a unit
// vector (normals) or values in 0..255 (colours); 7 x y z i r g b, or x y z r g b a when the last
// column is one constant (CloudCompare's alpha); 9 x y z with colours and normals in either order,
// 10 with intensity before them. Anything else: x y z and the rest extra fields column_4, ...
[[nodiscard]] ColumnLayout guessLayout(const std::vector<std::vector<double>>& sample);

}  // namespace pcan::io
