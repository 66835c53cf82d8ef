#include "io/common/json_value.h"

#include <charconv>
#include <cmath>

#include "io/common/mapped_file.h"

namespace pcan::io {

const JsonValue* JsonValue::find(std::string_view key) const {
  const Object* object = asObject();
  if (!object) return nullptr;
  for (const auto& [k, v] : *object) {
    if (k == key) return &v;
  }
  return nullptr;
}

namespace {

constexpr int kMaxDepth = 64;

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : m_text(text), m_name(name) {}

  core::Result<JsonValue> document() {
    JsonValue v;
    if (auto s = value(v, 0); !s) return s.error();
    skipSpace();
    if (m_at != m_text.size()) return fail("unexpected text after the JSON value").error();
    return v;
  }

 private:
  core::Status fail(const std::string& what) const {
    return core::makeByteError(core::ErrorCode::Malformed, what, m_name, m_at);
  }
  void skipSpace() {
    while (m_at < m_text.size() &&
           (m_text[m_at] == ' ' || m_text[m_at] == '\t' || m_text[m_at] == '\n' || m_text[m_at] == '\r')) {
      ++m_at;
    }
  }
  bool consume(std::string_view word) {
    if (m_text.substr(m_at, word.size()) != word) return false;
    m_at += word.size();
    return true;
  }

  core::Status value(JsonValue& out, int depth) {
    if (depth > kMaxDepth) return fail("JSON nested deeper than 64 levels");
    skipSpace();
    if (m_at >= m_text.size()) return fail("unexpected end of JSON");
    const char c = m_text[m_at];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      std::string s;
      if (auto st = string(s); !st) return st;
      out = JsonValue(std::move(s));
      return {};
    }
    if (consume("true")) return out = JsonValue(true), core::Status{};
    if (consume("false")) return out = JsonValue(false), core::Status{};
    if (consume("null")) return out = JsonValue(), core::Status{};
    return number(out);
  }

  core::Status number(JsonValue& out) {
    const std::size_t start = m_at;
    if (m_at < m_text.size() && m_text[m_at] == '-') ++m_at;
    if (m_at >= m_text.size() || !(m_text[m_at] >= '0' && m_text[m_at] <= '9')) {
      m_at = start;
      return fail("expected a JSON value");
    }
    double d = 0;
    auto [end, ec] = std::from_chars(m_text.data() + start, m_text.data() + m_text.size(), d);
    if (ec != std::errc() || !std::isfinite(d)) {
      m_at = start;
      return fail("number out of range");
    }
    m_at = static_cast<std::size_t>(end - m_text.data());
    out = JsonValue(d);
    return {};
  }

  static void appendUtf8(std::string& s, std::uint32_t cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool hex4(std::uint32_t& cp) {
    if (m_at + 4 > m_text.size()) return false;
    auto [end, ec] = std::from_chars(m_text.data() + m_at, m_text.data() + m_at + 4, cp, 16);
    if (ec != std::errc() || end != m_text.data() + m_at + 4) return false;
    m_at += 4;
    return true;
  }

  core::Status string(std::string& out) {
    ++m_at;  // opening quote
    while (m_at < m_text.size()) {
      const char c = m_text[m_at];
      if (c == '"') {
        ++m_at;
        return {};
      }
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in a JSON string");
      ++m_at;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (m_at >= m_text.size()) break;
      const char e = m_text[m_at++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = 0;
          if (!hex4(cp)) return fail("bad \\u escape");
          if (cp >= 0xD800 && cp < 0xDC00) {  // a surrogate pair
            std::uint32_t low = 0;
            if (!consume("\\u") || !hex4(low) || low < 0xDC00 || low >= 0xE000) return fail("unpaired surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          appendUtf8(out, cp);
          break;
        }
        default:
          --m_at;
          return fail("bad escape in a JSON string");
      }
    }
    return fail("unterminated JSON string");
  }

  core::Status array(JsonValue& out, int depth) {
    ++m_at;
    JsonValue::Array items;
    skipSpace();
    if (consume("]")) return out = JsonValue(std::move(items)), core::Status{};
    for (;;) {
      JsonValue item;
      if (auto s = value(item, depth + 1); !s) return s;
      items.push_back(std::move(item));
      skipSpace();
      if (consume("]")) break;
      if (!consume(",")) return fail("expected ',' or ']'");
    }
    out = JsonValue(std::move(items));
    return {};
  }

  core::Status object(JsonValue& out, int depth) {
    ++m_at;
    JsonValue::Object members;
    skipSpace();
    if (consume("}")) return out = JsonValue(std::move(members)), core::Status{};
    for (;;) {
      skipSpace();
      if (m_at >= m_text.size() || m_text[m_at] != '"') return fail("expected a quoted member name");
      std::string key;
      if (auto s = string(key); !s) return s;
      skipSpace();
      if (!consume(":")) return fail("expected ':'");
      JsonValue item;
      if (auto s = value(item, depth + 1); !s) return s;
      members.emplace_back(std::move(key), std::move(item));
      skipSpace();
      if (consume("}")) break;
      if (!consume(",")) return fail("expected ',' or '}'");
    }
    out = JsonValue(std::move(members));
    return {};
  }

  std::string_view m_text;
  const std::string& m_name;
  std::size_t m_at = 0;
};

}  // namespace

core::Result<JsonValue> parseJson(std::string_view text, const std::string& name) {
  return Parser(text, name).document();
}

core::Result<JsonValue> readJsonFile(const std::string& path) {
  auto file = MappedFile::open(path);
  if (!file) return file.error();
  return parseJson(std::string_view(file.value().data(), file.value().size()), path);
}

}  // namespace pcan::io
