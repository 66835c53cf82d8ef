#pragma once
// Readers of text point files: docs/formats.md, "XYZ, TXT, CSV" and "PTS".
//
// XYZ/TXT/CSV: one point a line; the separator (comma, semicolon or blanks) from the first data
// line; leading '#', '//' or '%' lines are comments, and a header of column names (a first line
// that is not numbers, or CloudCompare's "//X,Y,Z,R,G,B") names the columns; otherwise they are
// guessed from the first lines' values (column_layout.h), or given (`columns`).
// PTS (Leica): blocks of a count line, then that many lines of x y z [i] [r g b]; intensity kept as
// written (Leica's -2048..2047 or 0..255).
// Coordinates more than 1 km from zero get a whole-metre origin at the first point. A line whose
// number of values differs from the columns, a non-number or a NaN coordinate is refused with
// the line named, or with dropInvalid dropped and counted in a note.

#include <string>

#include "core/dataset.h"
#include "core/error.h"

namespace pcan::io {

struct TextReadOptions {
  std::string columns;       // "x,y,z,r,g,b": what each column holds, instead of guessing
  bool dropInvalid = false;  // drop the lines that do not fit instead of failing
};

[[nodiscard]] core::Result<core::Dataset> readXyz(const std::string& path, const TextReadOptions& options = {});
[[nodiscard]] core::Result<core::Dataset> readPts(const std::string& path, const TextReadOptions& options = {});
// The same on bytes in memory; `name` only appears in messages (fuzz targets, tests).
[[nodiscard]] core::Result<core::Dataset> readXyzBuffer(const char* data, std::size_t size, const std::string& name,
                                                        const TextReadOptions& options = {});
[[nodiscard]] core::Result<core::Dataset> readPtsBuffer(const char* data, std::size_t size, const std::string& name,
                                                        const TextReadOptions& options = {});

}  // namespace pcan::io
