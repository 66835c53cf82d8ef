#pragma once
// Error and Result<T>: how every fallible core, io and cli function reports failure.
// No exception leaves a module's public API; a reader that meets bad input returns an Error whose
// message follows one grammar (docs/architecture.md):
//   text files:   "room.ply:7: element 'vertex' count 'abc' is not a number"
//   binary files: "room.pcf@byte 48: point count 9000000 needs 396000000 bytes but 120 remain"

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace pcan::core {

enum class ErrorCode {
  IoFailure,      // open/read/write/rename failed (errno text in the message)
  UnknownFormat,  // extension, magic or format line not recognised
  UnsupportedVersion,
  Malformed,        // syntax or structure wrong
  Truncated,        // file ends before the header says it should
  CountMismatch,    // a count disagrees with the data or with another count
  InvalidValue,     // NaN/inf or out-of-range number
  InvalidArgument,  // caller's options are wrong
  Cancelled,
};

struct Error {
  ErrorCode code = ErrorCode::Malformed;
  std::string message;                      // what went wrong, without the position prefix
  std::string path;                         // file concerned, may be empty
  std::optional<std::uint64_t> line;        // 1-based, text formats
  std::optional<std::uint64_t> byteOffset;  // binary formats

  // "path:line: message", "path@byte N: message", "path: message" or just "message".
  [[nodiscard]] std::string describe() const;
};

[[nodiscard]] Error makeError(ErrorCode code, std::string message, std::string path = {});
[[nodiscard]] Error makeLineError(ErrorCode code, std::string message, std::string path, std::uint64_t line);
[[nodiscard]] Error makeByteError(ErrorCode code, std::string message, std::string path, std::uint64_t byteOffset);

// What error() gives on success (a caller's mistake, but never undefined behaviour).
[[nodiscard]] const Error& noError();

// Either a value or an Error. Deliberately small: ok(), value(), error(), and moving out.
// value() on an error throws std::bad_variant_access; error() on success gives noError().
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : m_state(std::in_place_index<0>, std::move(value)) {}
  Result(Error error) : m_state(std::in_place_index<1>, std::move(error)) {}

  [[nodiscard]] bool ok() const { return m_state.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(m_state); }
  const T& value() const& { return std::get<0>(m_state); }
  T&& value() && { return std::get<0>(std::move(m_state)); }
  const Error& error() const {
    const Error* e = std::get_if<1>(&m_state);
    return e ? *e : noError();
  }

 private:
  std::variant<T, Error> m_state;
};

// Result<void>: success or an Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : m_error(std::move(error)) {}

  [[nodiscard]] bool ok() const { return !m_error.has_value(); }
  explicit operator bool() const { return ok(); }
  const Error& error() const { return m_error ? *m_error : noError(); }

 private:
  std::optional<Error> m_error;
};

using Status = Result<void>;

}  // namespace pcan::core
