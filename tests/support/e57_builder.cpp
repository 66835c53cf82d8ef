#include "support/e57_builder.h"

#include <algorithm>

namespace pcan::test {

std::uint32_t slowCrc32c(const std::uint8_t* p, std::size_t n) {
  std::uint32_t crc = 0xFFFFFFFF;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ ((crc & 1) ? 0x82F63B78u : 0u);
  }
  return ~crc;
}

void BitWriter::add(std::uint64_t value, int bits) {
  for (int b = 0; b < bits; ++b) {
    if (m_bit % 8 == 0) m_bytes.push_back(0);
    if ((value >> b) & 1) m_bytes.back() = static_cast<char>(m_bytes.back() | (1 << (m_bit % 8)));
    ++m_bit;
  }
}

std::string E57Builder::bytes(const std::string& xmlOverride) const {
  std::string logical(48, '\0');
  std::string scansXml;
  for (const ScanData& s : m_scans) {
    while (logical.size() % 4) logical.push_back('\0');
    const std::uint64_t start = logical.size();
    std::string section;
    std::vector<std::size_t> sent(s.bytestreams.size(), 0);
    bool more = true;
    while (more) {
      more = false;
      std::string packet;
      packet.push_back(1);
      packet.push_back(0);
      put<std::uint16_t>(packet, 0);  // length, set below
      put<std::uint16_t>(packet, static_cast<std::uint16_t>(s.bytestreams.size()));
      std::string buffers;
      for (std::size_t k = 0; k < s.bytestreams.size(); ++k) {
        const std::size_t n = std::min(packetBytes, s.bytestreams[k].size() - sent[k]);
        put<std::uint16_t>(packet, static_cast<std::uint16_t>(n));
        buffers.append(s.bytestreams[k], sent[k], n);
        sent[k] += n;
        more = more || sent[k] < s.bytestreams[k].size();
      }
      packet += buffers;
      while (packet.size() % 4) packet.push_back('\0');
      const auto lengthMinus1 = static_cast<std::uint16_t>(packet.size() - 1);
      std::memcpy(&packet[2], &lengthMinus1, 2);
      section += packet;
    }
    std::string header;
    header.push_back(1);
    header.append(7, '\0');
    put<std::uint64_t>(header, 32 + section.size());
    put<std::uint64_t>(header, physical(start + 32));
    put<std::uint64_t>(header, 0);
    logical += header + section;
    scansXml += "<vectorChild type=\"Structure\"><name type=\"String\"><![CDATA[scan]]></name>" + s.extraXml +
                "<points type=\"CompressedVector\" fileOffset=\"" + std::to_string(physical(start)) +
                "\" recordCount=\"" + std::to_string(s.records) + "\"><prototype type=\"Structure\">" +
                s.prototypeXml + "</prototype><codecs type=\"Vector\"/></points></vectorChild>";
  }
  const std::string xml = xmlOverride.empty() ? "<?xml version=\"1.0\"?><e57Root type=\"Structure\" "
                                                "xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\">"
                                                "<data3D type=\"Vector\" allowHeterogeneousChildren=\"1\">" +
                                                    scansXml + "</data3D><images2D type=\"Vector\"/></e57Root>"
                                              : xmlOverride;
  const std::uint64_t xmlAt = logical.size();
  logical += xml;
  while (logical.size() % kPageData) logical.push_back('\0');
  std::string header;
  header += "ASTM-E57";
  put<std::uint32_t>(header, 1);
  put<std::uint32_t>(header, 0);
  put<std::uint64_t>(header, logical.size() / kPageData * kPageBytes);
  put<std::uint64_t>(header, physical(xmlAt));
  put<std::uint64_t>(header, xml.size());
  put<std::uint64_t>(header, kPageBytes);
  logical.replace(0, 48, header);
  std::string file;
  file.reserve(logical.size() / kPageData * kPageBytes);
  for (std::size_t at = 0; at < logical.size(); at += kPageData) {
    const auto* page = reinterpret_cast<const std::uint8_t*>(logical.data() + at);
    const std::uint32_t crc = slowCrc32c(page, kPageData);
    file.append(logical, at, kPageData);
    for (int shift = 24; shift >= 0; shift -= 8) file.push_back(static_cast<char>((crc >> shift) & 0xFF));
  }
  return file;
}

}  // namespace pcan::test
