#pragma once
// JsonValue: a small JSON reader for the files this project writes itself (the simulation's
// truth.json). RFC 8259 values; numbers as double; objects keep their key order. Errors name the
// file and the byte offset; nesting deeper than 64 levels is refused rather than recursed into.

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/error.h"

namespace pcan::io {

class JsonValue {
 public:
  using Array = std::vector<JsonValue>;
  using Object = std::vector<std::pair<std::string, JsonValue>>;

  JsonValue() = default;  // null
  explicit JsonValue(bool b) : m_value(b) {}
  explicit JsonValue(double d) : m_value(d) {}
  explicit JsonValue(std::string s) : m_value(std::move(s)) {}
  explicit JsonValue(Array a) : m_value(std::move(a)) {}
  explicit JsonValue(Object o) : m_value(std::move(o)) {}

  [[nodiscard]] bool isNull() const { return std::holds_alternative<std::monostate>(m_value); }
  [[nodiscard]] const bool* asBool() const { return std::get_if<bool>(&m_value); }
  [[nodiscard]] const double* asNumber() const { return std::get_if<double>(&m_value); }
  [[nodiscard]] const std::string* asString() const { return std::get_if<std::string>(&m_value); }
  [[nodiscard]] const Array* asArray() const { return std::get_if<Array>(&m_value); }
  [[nodiscard]] const Object* asObject() const { return std::get_if<Object>(&m_value); }
  // The member named `key` of an object, or nullptr (also when this is not an object).
  [[nodiscard]] const JsonValue* find(std::string_view key) const;

 private:
  std::variant<std::monostate, bool, double, std::string, Array, Object> m_value;
};

// `name` appears in error messages ("truth.json@byte 120: expected ':'").
[[nodiscard]] core::Result<JsonValue> parseJson(std::string_view text, const std::string& name);
[[nodiscard]] core::Result<JsonValue> readJsonFile(const std::string& path);

}  // namespace pcan::io
