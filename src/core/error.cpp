#include "core/error.h"

namespace pcan::core {

std::string Error::describe() const {
  std::string out;
  if (!path.empty()) {
    out = path;
    if (line) {
      out += ':' + std::to_string(*line);
    } else if (byteOffset) {
      out += "@byte " + std::to_string(*byteOffset);
    }
    out += ": ";
  }
  return out + message;
}

const Error& noError() {
  static const Error none{ErrorCode::InvalidArgument, "no error: the operation succeeded", {}, {}, {}};
  return none;
}

Error makeError(ErrorCode code, std::string message, std::string path) {
  Error e;
  e.code = code;
  e.message = std::move(message);
  e.path = std::move(path);
  return e;
}

Error makeLineError(ErrorCode code, std::string message, std::string path, std::uint64_t line) {
  Error e = makeError(code, std::move(message), std::move(path));
  e.line = line;
  return e;
}

Error makeByteError(ErrorCode code, std::string message, std::string path, std::uint64_t byteOffset) {
  Error e = makeError(code, std::move(message), std::move(path));
  e.byteOffset = byteOffset;
  return e;
}

}  // namespace pcan::core
