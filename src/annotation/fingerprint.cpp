#include "annotation/fingerprint.h"

#include <array>

namespace pcan::annotation {

namespace {

class Fnv1a {
 public:
  void mix(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) m_hash = (m_hash ^ bytes[i]) * 1099511628211ull;
  }
  void mix(const std::string& text) {
    const auto size = static_cast<std::uint32_t>(text.size());
    mix(&size, sizeof size);  // the length too: ("ab", "c") is not ("a", "bc")
    mix(text.data(), text.size());
  }
  [[nodiscard]] std::uint64_t value() const { return m_hash; }

 private:
  std::uint64_t m_hash = 14695981039346656037ull;
};

std::uint64_t fingerprintOf(const Annotation& a, bool withView) {
  Fnv1a h;
  for (const auto& [id, g] : a.groups()) {
    const GroupAttributes& t = g.attributes;
    const std::array<std::uint32_t, 6> fields{id,
                                              t.colour.r + 256u * t.colour.g + 65536u * t.colour.b,
                                              t.locked,
                                              withView && t.visible,
                                              withView && t.selected,
                                              t.primitive ? 1u + static_cast<unsigned>(t.primitive->type) : 0u};
    h.mix(fields.data(), sizeof fields);
    h.mix(t.name);
    h.mix(t.label);
    if (t.primitive) h.mix(t.primitive->parameters.data(), sizeof t.primitive->parameters);
    const auto pixels = static_cast<std::uint64_t>(g.invalidPixels.size());
    h.mix(&pixels, sizeof pixels);
    for (const core::InvalidPixelRef& p : g.invalidPixels) {
      h.mix(&p.map, sizeof p.map);
      h.mix(&p.pixel, sizeof p.pixel);
    }
  }
  h.mix(a.pointGroups().data(), a.pointGroups().size_bytes());
  return h.value();
}

}  // namespace

std::uint64_t fingerprint(const Annotation& a) { return fingerprintOf(a, true); }
std::uint64_t editFingerprint(const Annotation& a) { return fingerprintOf(a, false); }

}  // namespace pcan::annotation
