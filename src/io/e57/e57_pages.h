#pragma once
// The physical layer of an E57 file (ASTM E2807, section 8.2): 1024-byte pages, each 1020 bytes of
// data and a big-endian CRC-32C of them. Logical offsets count data bytes only; a physical offset
// is the byte in the file. Every page's checksum is checked when the file is opened.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace pcan::io::e57 {

constexpr std::size_t kPageBytes = 1024, kPageData = 1020;

// CRC-32C (Castagnoli, reflected 0x82F63B78), as E57 checksums its pages.
[[nodiscard]] std::uint32_t crc32c(const std::uint8_t* data, std::size_t size);

class Pages {
 public:
  // Checks that the file is whole pages and every page's checksum.
  [[nodiscard]] static core::Result<Pages> open(const std::uint8_t* data, std::size_t size, std::string path);

  [[nodiscard]] std::uint64_t logicalSize() const { return m_size / kPageBytes * kPageData; }
  // The logical offset of a physical one; fails for a checksum's bytes or beyond the file.
  [[nodiscard]] core::Result<std::uint64_t> logical(std::uint64_t physical, const char* what) const;
  // Copies n logical bytes from logical offset `at`; fails past the end (naming `what`).
  [[nodiscard]] core::Status read(std::uint64_t at, std::size_t n, std::uint8_t* out, const char* what) const;
  [[nodiscard]] core::Error error(core::ErrorCode code, std::string message, std::uint64_t logicalOffset) const;

 private:
  const std::uint8_t* m_data = nullptr;
  std::size_t m_size = 0;
  std::string m_path;
};

}  // namespace pcan::io::e57
