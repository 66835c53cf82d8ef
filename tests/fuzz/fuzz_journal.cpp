// libFuzzer target: the annotation journal reader on any bytes, and the replay of what it reads
// onto an annotation of the journal's own size (small ones only): a record that decodes but does
// not fit the state must be refused, never applied in part.
#include <cstdint>
#include <cstdlib>

#include "annotation/fingerprint.h"
#include "io/annotation/journal.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pcan;
  auto j = io::parseJournal(reinterpret_cast<const char*>(data), size, "fuzz.journal");
  if (!j.ok()) return 0;
  if (j.value().validBytes + j.value().droppedBytes != size) std::abort();
  if (j.value().base.pointCount > 100000 || j.value().base.mapCount > 8) return 0;
  annotation::Annotation a(j.value().base.pointCount, std::vector<std::uint64_t>(j.value().base.mapCount, 64));
  io::JournalContents contents = j.value();
  contents.base = io::journalBaseOf(a);  // replay whatever it holds onto an empty state
  for (const annotation::Change& c : contents.changes) {
    const std::uint64_t before = annotation::fingerprint(a);
    if (!a.applyChange(c).ok() && annotation::fingerprint(a) != before) std::abort();  // refused means untouched
  }
  return 0;
}
