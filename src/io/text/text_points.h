#pragma once
// The body of a text point file (XYZ, TXT, CSV, a PTS block): one point a non-blank line, its
// values in the columns a ColumnLayout names, parsed on both cores straight into the cloud
// (text_scan.h's line index). A line with another number of values, a value that is not a
// number, or a NaN/inf coordinate is an error naming the file's line, or with dropInvalid a line
// dropped and counted.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/point_cloud.h"
#include "io/text/column_layout.h"

namespace pcan::io {

struct TextBody {
  const char* file;  // the file's first byte: line numbers count from it
  const char* begin;
  const char* end;
  char separator = ' ';  // ' ': runs of blanks; ',' or ';': that character, blanks around it allowed
  std::string path;
};

// Splits a line into its values' texts (reused vector); the line without its "\n".
void splitValues(std::string_view line, char separator, std::vector<std::string_view>& out);

// The first lines' values, for guessLayout and the colour scale: up to `lines` rows, each
// line's numbers (a line that is not all numbers ends the sample).
[[nodiscard]] std::vector<std::vector<double>> sampleRows(const TextBody& body, std::size_t lines);

// How colour values become bytes: 0..255 as they are, 16-bit (above 255 in the sample) by
// 255/65535, fractions (at most 1 and not whole) by 255. Decided from the sample's colours.
[[nodiscard]] double colourScale(const std::vector<std::vector<double>>& sample, const ColumnLayout& layout);

struct TextAppend {
  std::size_t appended = 0;
  std::size_t dropped = 0;
};
// Appends the body's points to `cloud` (whose origin is set: positions are offsets from it),
// creating the attribute arrays the layout names; colour values times colourFactor.
[[nodiscard]] core::Result<TextAppend> appendTextPoints(const TextBody& body, const ColumnLayout& layout,
                                                        double colourFactor, bool dropInvalid, core::PointCloud& cloud);

}  // namespace pcan::io
