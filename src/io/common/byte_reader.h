#pragma once
// ByteReader: bounds-checked little-endian reads from a mapped binary file. Every failure names the
// file and the byte offset; sizes are checked against the bytes left before anything is allocated.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.h"
#include "io/common/mapped_file.h"

namespace pcan::io {

class ByteReader {
 public:
  ByteReader(const char* data, std::size_t size, std::string path)
      : m_data(data), m_size(size), m_path(std::move(path)) {}
  // Over a mapped file: a large one's arrays are mapped and given back as they are copied, so the
  // file's pages do not stay resident beside the arrays made of them.
  explicit ByteReader(const MappedFile& file) : ByteReader(file.data(), file.size(), file.path()) { m_file = &file; }

  [[nodiscard]] std::size_t offset() const { return m_pos; }
  [[nodiscard]] std::size_t remaining() const { return m_size - m_pos; }
  [[nodiscard]] const std::string& path() const { return m_path; }

  template <typename T>
  core::Status read(T& out, const char* what) {
    if (remaining() < sizeof(T)) return truncated(sizeof(T), what);
    std::memcpy(&out, m_data + m_pos, sizeof(T));
    m_pos += sizeof(T);
    return {};
  }
  // uint16 length, then that many bytes.
  core::Status readString(std::string& out, const char* what);
  // Checks that count items of itemBytes each fit in what is left (no overflow), without reading.
  core::Status require(std::uint64_t count, std::size_t itemBytes, const char* what) const;
  // Copies count * sizeof(T) bytes into dst (already sized by the caller after require()).
  template <typename T>
  core::Status readArray(T* dst, std::uint64_t count, const char* what) {
    if (auto s = require(count, sizeof(T), what); !s) return s;
    const auto bytes = static_cast<std::size_t>(count) * sizeof(T);
    copyOut(reinterpret_cast<char*>(dst), bytes);
    return {};
  }
  // Magic tag (8 bytes), then a uint32 version no newer than maxVersion, then uint32 reserved.
  core::Status readPreamble(const char (&magic)[9], std::uint32_t maxVersion, std::uint32_t& version);
  [[nodiscard]] core::Error error(core::ErrorCode code, std::string message) const {
    return core::makeByteError(code, std::move(message), m_path, m_pos);
  }

 private:
  core::Status truncated(std::uint64_t wanted, const char* what) const;
  void copyOut(char* dst, std::size_t bytes);

  const char* m_data;
  std::size_t m_size;
  std::size_t m_pos = 0;
  std::string m_path;
  const MappedFile* m_file = nullptr;
};

}  // namespace pcan::io
