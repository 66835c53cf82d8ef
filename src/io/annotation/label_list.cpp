#include "io/annotation/label_list.h"

#include <algorithm>
#include <set>

#include "io/common/json_value.h"
#include "io/common/mapped_file.h"
#include "io/common/text_scan.h"

namespace pcan::io {

namespace {

bool hexColour(std::string_view s, core::Rgb8& out) {
  if (s.size() != 7 || s[0] != '#') return false;
  const auto digit = [](char c) {
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
  };
  int v[6];
  for (int i = 0; i < 6; ++i) {
    if ((v[i] = digit(s[static_cast<std::size_t>(i) + 1])) < 0) return false;
  }
  out = {static_cast<std::uint8_t>(16 * v[0] + v[1]), static_cast<std::uint8_t>(16 * v[2] + v[3]),
         static_cast<std::uint8_t>(16 * v[4] + v[5])};
  return true;
}

// The line's words; a double-quoted word may hold spaces. Returns false on an unclosed quote.
bool splitWords(std::string_view line, std::vector<std::string>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i == line.size()) break;
    std::string word;
    if (line[i] == '"') {
      const std::size_t close = line.find('"', i + 1);
      if (close == std::string_view::npos) return false;
      word = std::string(line.substr(i + 1, close - i - 1));
      i = close + 1;
    } else {
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') word += line[i++];
    }
    out.push_back(std::move(word));
  }
  return true;
}

core::Result<std::vector<LabelEntry>> parseText(std::string_view text, const std::string& name) {
  std::vector<LabelEntry> out;
  std::vector<std::string> words;
  auto read = forEachLine(text, [&](std::string_view line, std::uint64_t number) -> core::Status {
    if (!splitWords(line, words)) {
      return core::makeLineError(core::ErrorCode::Malformed, "a quote is not closed", name, number);
    }
    if (words.empty() || words[0].starts_with("//")) return {};
    LabelEntry e;
    e.name = words[0];
    for (std::size_t w = 1; w < words.size(); ++w) {
      core::Rgb8 c;
      if (!e.colour && hexColour(words[w], c)) {
        e.colour = c;
      } else if (!e.hotkey && words[w].size() == 1) {
        e.hotkey = words[w][0];
      } else {
        std::string message = "expected NAME [#RRGGBB] [KEY], found '";
        message += words[w];
        message += "'";
        return core::makeLineError(core::ErrorCode::Malformed, std::move(message), name, number);
      }
    }
    if (e.name.empty()) return core::makeLineError(core::ErrorCode::Malformed, "an empty label name", name, number);
    out.push_back(std::move(e));
    return {};
  });
  if (!read) return read.error();
  return out;
}

core::Result<std::vector<LabelEntry>> parseJsonList(std::string_view text, const std::string& name) {
  auto json = parseJson(text, name);
  if (!json) return json.error();
  const JsonValue* list = json.value().asArray() ? &json.value() : json.value().find("labels");
  if (!list || !list->asArray()) {
    return core::makeError(core::ErrorCode::Malformed, "expected an array of labels, or {\"labels\": [...]}", name);
  }
  std::vector<LabelEntry> out;
  for (const JsonValue& item : *list->asArray()) {
    const auto bad = [&](const std::string& why) {
      return core::makeError(core::ErrorCode::Malformed, "label " + std::to_string(out.size() + 1) + ": " + why, name);
    };
    const JsonValue* n = item.find("name");
    if (!n || !n->asString() || n->asString()->empty()) return bad("needs a \"name\"");
    LabelEntry e;
    e.name = *n->asString();
    if (const JsonValue* c = item.find("colour"); c && !c->isNull()) {
      const JsonValue::Array* rgb = c->asArray();
      if (!rgb || rgb->size() != 3) return bad("\"colour\" must be [r, g, b]");
      std::uint8_t v[3];
      for (int k = 0; k < 3; ++k) {
        const double* x = (*rgb)[static_cast<std::size_t>(k)].asNumber();
        if (!x || *x < 0 || *x > 255 || *x != static_cast<int>(*x)) return bad("colour values are whole numbers 0 to 255");
        v[k] = static_cast<std::uint8_t>(*x);
      }
      e.colour = core::Rgb8{v[0], v[1], v[2]};
    }
    if (const JsonValue* h = item.find("hotkey"); h && !h->isNull()) {
      if (!h->asString() || h->asString()->size() != 1) return bad("\"hotkey\" must be one character");
      e.hotkey = (*h->asString())[0];
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

core::Result<std::vector<LabelEntry>> parseLabelList(std::string_view text, const std::string& name) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = first != std::string_view::npos && (text[first] == '[' || text[first] == '{');
  auto list = json ? parseJsonList(text, name) : parseText(text, name);
  if (!list) return list;
  std::set<std::string> names;
  std::set<char> keys;
  for (const LabelEntry& e : list.value()) {
    if (!names.insert(e.name).second) {
      return core::makeError(core::ErrorCode::Malformed, "label " + e.name + " is listed twice", name);
    }
    if (e.hotkey && !keys.insert(*e.hotkey).second) {
      return core::makeError(core::ErrorCode::Malformed, std::string("hotkey ") + *e.hotkey + " is used twice", name);
    }
  }
  return list;
}

core::Result<std::vector<LabelEntry>> readLabelList(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return parseLabelList(std::string_view(file.value().data(), file.value().size()), path);
}

}  // namespace pcan::io
