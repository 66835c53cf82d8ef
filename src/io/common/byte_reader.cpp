#include "io/common/byte_reader.h"

#include <algorithm>

namespace pcan::io {

using core::ErrorCode;

core::Status ByteReader::truncated(std::uint64_t wanted, const char* what) const {
  return error(ErrorCode::Truncated, std::string(what) + " needs " + std::to_string(wanted) + " bytes but " +
                                         std::to_string(remaining()) + " remain");
}

core::Status ByteReader::readString(std::string& out, const char* what) {
  std::uint16_t length = 0;
  if (auto s = read(length, what); !s) return s;
  if (remaining() < length) return truncated(length, what);
  out.assign(m_data + m_pos, length);
  m_pos += length;
  return {};
}

core::Status ByteReader::require(std::uint64_t count, std::size_t itemBytes, const char* what) const {
  if (itemBytes > 0 && count > remaining() / itemBytes) {
    return error(ErrorCode::Truncated, std::string(what) + ": " + std::to_string(count) + " entries of " +
                                           std::to_string(itemBytes) + " bytes do not fit in the " +
                                           std::to_string(remaining()) + " bytes left");
  }
  return {};
}

core::Status ByteReader::readPreamble(const char (&magic)[9], std::uint32_t maxVersion, std::uint32_t& version) {
  // "PCAN_GLF" names GLF; "PCANJRNL" is the journal.
  const std::string format = std::string(magic).starts_with("PCAN_") ? std::string(magic + 5) : std::string("journal");
  if (remaining() < 16 || std::memcmp(m_data, magic, 8) != 0) {
    return error(ErrorCode::UnknownFormat,
                 "not a " + format + " file (no '" + magic + "' tag at the start)");
  }
  m_pos = 8;
  std::uint32_t reserved = 0;
  if (auto s = read(version, "version"); !s) return s;
  if (version == 0 || version > maxVersion) {
    m_pos = 8;
    return error(ErrorCode::UnsupportedVersion, format + " version " + std::to_string(version) +
                                                    " is not supported (this build reads up to " +
                                                    std::to_string(maxVersion) + "; written by a newer version?)");
  }
  return read(reserved, "reserved field");
}

void ByteReader::copyOut(char* dst, std::size_t bytes) {
  constexpr std::size_t kStretch = std::size_t{16} << 20;
  const bool paged = m_file && m_file->isPaged();
  for (std::size_t done = 0; done < bytes;) {
    const std::size_t n = paged ? std::min(kStretch, bytes - done) : bytes - done;
    if (paged) m_file->populate(m_pos, n);
    std::memcpy(dst + done, m_data + m_pos, n);
    if (paged) m_file->giveBack(m_pos, n);
    m_pos += n;
    done += n;
  }
}

}  // namespace pcan::io
