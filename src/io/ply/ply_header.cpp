// PLY header parsing: docs/formats.md, "PLY". Every line is checked; counts are parsed strictly.
#include "io/ply/ply_header.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <string_view>
#include <vector>

#include "core/ids.h"
#include "io/common/text_scan.h"

namespace pcan::io::ply {

using core::ErrorCode;
using core::makeLineError;

bool Element::hasLists() const {
  for (const auto& p : properties) {
    if (p.isList) return true;
  }
  return false;
}

std::size_t Element::fixedRowBytes() const {
  std::size_t bytes = 0;
  for (const auto& p : properties) bytes += core::scalarSize(p.type);
  return bytes;
}

int Element::findProperty(std::string_view wanted) const {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == wanted) return static_cast<int>(i);
  }
  return -1;
}

int Header::findElement(std::string_view wanted) const {
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == wanted) return static_cast<int>(i);
  }
  return -1;
}

namespace {

// Splits a header line into whitespace-separated words.
std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlankChar(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !isBlankChar(line[j])) ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

std::string typeList() {
  return "char uchar short ushort int uint float double (or int8 ... float64)";
}

std::string lowerCase(std::string_view word) {
  std::string lower(word);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower;
}

bool isComment(std::string_view word) {
  const std::string lower = lowerCase(word);
  return lower == "comment" || lower == "obj_info";
}

// The keyword a word is one or two edits from (a typo, not free text), or nullptr.
const char* misspeltKeyword(std::string_view word) {
  static constexpr const char* kKeywords[] = {"format", "comment", "obj_info", "element", "property", "end_header"};
  const auto distance = [](std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t above = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  const std::string lower = lowerCase(word);
  for (const char* k : kKeywords) {
    if (distance(lower, k) <= 2) return k;
  }
  return nullptr;
}

}  // namespace

core::Result<Header> parseHeader(const char* data, std::size_t size, const std::string& path) {
  Header header;
  // A header longer than this is not a PLY header; stops a binary file from being scanned whole.
  constexpr std::size_t kMaxHeaderBytes = 1 << 20;
  const char* end = data + std::min(size, kMaxHeaderBytes);
  const char* p = data;
  std::uint64_t lineNo = 0;
  bool sawFormat = false;
  auto err = [&](ErrorCode code, std::string msg) { return makeLineError(code, std::move(msg), path, lineNo); };

  while (true) {
    if (p >= end) {
      ++lineNo;
      return err(ErrorCode::Truncated,
                 size > kMaxHeaderBytes ? "no 'end_header' in the first 1 MiB" : "file ends before 'end_header'");
    }
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    if (!nl) {
      ++lineNo;
      return err(ErrorCode::Truncated, "file ends before 'end_header'");
    }
    std::string_view line(p, static_cast<std::size_t>(static_cast<const char*>(nl) - p));
    p = static_cast<const char*>(nl) + 1;
    ++lineNo;
    const auto words = splitWords(line);

    if (lineNo == 1) {
      if (words.size() != 1 || words[0] != "ply") {
        return err(ErrorCode::UnknownFormat,
                   "expected 'ply' as the first line, found '" + std::string(line.substr(0, 40)) + "'");
      }
      continue;
    }
    if (words.empty()) continue;
    const std::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") {
      auto rest = line.substr(line.find(keyword) + keyword.size());
      header.comments.emplace_back(rest.substr(rest.empty() ? 0 : 1));
    } else if (keyword == "format") {
      if (words.size() != 3) return err(ErrorCode::Malformed, "expected 'format <encoding> 1.0'");
      if (words[1] == "ascii") {
        header.encoding = Encoding::Ascii;
      } else if (words[1] == "binary_little_endian") {
        header.encoding = Encoding::BinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.encoding = Encoding::BinaryBigEndian;
      } else {
        return err(ErrorCode::UnknownFormat, "unknown encoding '" + std::string(words[1]) +
                                                 "'; expected ascii, binary_little_endian or binary_big_endian");
      }
      if (words[2] != "1.0" && words[2] != "1") {
        return err(ErrorCode::UnsupportedVersion, "unsupported PLY version '" + std::string(words[2]) + "'");
      }
      sawFormat = true;
    } else if (keyword == "element") {
      if (words.size() != 3) return err(ErrorCode::Malformed, "expected 'element <name> <count>'");
      Element element;
      element.name = std::string(words[1]);
      element.headerLine = lineNo;
      const auto countText = words[2];
      auto [next, ec] = std::from_chars(countText.data(), countText.data() + countText.size(), element.count);
      if (ec != std::errc() || next != countText.data() + countText.size()) {
        return err(ErrorCode::Malformed,
                   "element '" + element.name + "' count '" + std::string(countText) + "' is not a number");
      }
      if (element.name == "vertex" && element.count > core::kMaxPoints) {
        return err(ErrorCode::InvalidValue, "element 'vertex' count " + std::string(countText) + " exceeds the " +
                                                std::to_string(core::kMaxPoints) + " points a dataset can hold");
      }
      header.elements.push_back(std::move(element));
    } else if (keyword == "property") {
      if (header.elements.empty()) return err(ErrorCode::Malformed, "property before any element");
      Property prop;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5)
          return err(ErrorCode::Malformed, "expected 'property list <count type> <item type> <name>'");
        auto countType = core::parsePlyTypeName(words[2]);
        auto itemType = core::parsePlyTypeName(words[3]);
        if (!countType || !itemType) {
          return err(ErrorCode::UnknownFormat, "unknown type '" + std::string(countType ? words[3] : words[2]) +
                                                   "'; expected one of " + typeList());
        }
        if (!core::isIntegral(*countType)) return err(ErrorCode::Malformed, "list count type must be an integer type");
        prop.isList = true;
        prop.listCountType = *countType;
        prop.type = *itemType;
        prop.name = std::string(words[4]);
      } else {
        if (words.size() != 3) return err(ErrorCode::Malformed, "expected 'property <type> <name>'");
        auto type = core::parsePlyTypeName(words[1]);
        if (!type) {
          return err(ErrorCode::UnknownFormat,
                     "unknown type '" + std::string(words[1]) + "'; expected one of " + typeList());
        }
        prop.type = *type;
        prop.name = std::string(words[2]);
      }
      auto& element = header.elements.back();
      if (element.findProperty(prop.name) >= 0) {
        return err(ErrorCode::Malformed, "element '" + element.name + "' declares property '" + prop.name + "' twice");
      }
      element.properties.push_back(std::move(prop));
    } else if (keyword == "end_header") {
      if (!sawFormat) return err(ErrorCode::Malformed, "no 'format' line before 'end_header'");
      header.bodyOffset = static_cast<std::size_t>(p - data);
      header.bodyFirstLine = lineNo + 1;
      return header;
    } else if (isComment(keyword)) {  // "Comment", "COMMENT": the keyword in another case
      header.comments.emplace_back(line.substr(std::min(line.size(), line.find(keyword) + keyword.size() + 1)));
    } else if (const char* meant = misspeltKeyword(keyword)) {
      return err(ErrorCode::Malformed,
                 "unknown header keyword '" + std::string(keyword) + "' (a misspelt '" + meant + "'?)");
    } else {
      // Free text without "comment" (Blender 2.4x writes its credit line so): kept as a comment.
      header.comments.emplace_back(line);
      header.notes.push_back("header line " + std::to_string(lineNo) +
                             " is free text without the 'comment' keyword: read as a comment");
    }
  }
}

}  // namespace pcan::io::ply
