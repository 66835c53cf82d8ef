#include "document/document.h"

#include <algorithm>

#include <filesystem>
#include <new>

#include "annotation/fingerprint.h"
#include "io/annotation/label_exports.h"
#include "io/common/output_check.h"
#include "io/common/staged_files.h"
#include "io/packet/labelling_files.h"
#include "io/packet/pcf.h"

namespace pcan::document {

namespace fs = std::filesystem;

namespace {

core::Error refused(std::string message, std::string path = {}) {
  return core::makeError(core::ErrorCode::InvalidArgument, std::move(message), std::move(path));
}

std::vector<std::uint64_t> mapPixelCounts(const core::Dataset& d) {
  std::vector<std::uint64_t> counts;
  for (const core::PanoramicMap& m : d.maps) counts.push_back(m.pixelCount());
  return counts;
}

// Exceptions (an allocation that fails, a filesystem error) end as an error naming the operation,
// never through the caller.
template <typename Body>
auto guarded(const std::string& operation, const std::string& path, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return core::makeError(core::ErrorCode::IoFailure, operation + ": out of memory", path);
  } catch (const std::exception& e) {
    return core::makeError(core::ErrorCode::IoFailure, operation + ": " + e.what(), path);
  }
}

bool existsQuietly(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

}  // namespace

Document::Document(std::vector<std::string> inputs, std::shared_ptr<const core::Dataset> dataset,
                   annotation::Annotation annotation)
    : m_inputs(std::move(inputs)),
      m_dataset(std::move(dataset)),
      m_indexes(std::make_unique<IndexCache>(m_dataset)),
      m_annotation(std::move(annotation)) {
  // The journal is one listener, from the start: it records only while a journal is open.
  m_annotation.subscribe([this](const annotation::ChangeNotice& notice) { journalChange(notice); });
}

Document::~Document() {
  if (m_journal) (void)m_journal->sync();
}

core::Result<std::unique_ptr<Document>> Document::open(const std::vector<std::string>& inputs,
                                                       const OpenOptions& options) {
  const std::string first = inputs.empty() ? std::string() : inputs.front();
  return guarded("opening", first, [&]() -> core::Result<std::unique_ptr<Document>> {
    if (inputs.empty()) return refused("nothing to open");
    if (options.glf.empty() != options.slf.empty()) {
      return refused("an annotation is a GLF and an SLF: give both", options.glf.empty() ? options.slf : options.glf);
    }
    const std::optional<PacketPaths> packet = packetOf(inputs);
    if (packet && !options.glf.empty()) {
      return refused("a packet opens with its own annotation (" + packet->glf + "); import the other one instead",
                     options.glf);
    }
    if (packet) {  // a save that crashed between its renames is finished first
      if (auto f = io::StagedFileSet::finishCommit(packet->pcf); !f) return f.error();
    }
    const std::vector<std::string> loaded = packet ? std::vector<std::string>{packet->pcf} : inputs;
    auto d = loadDataset(loaded, options.load);
    if (!d) return d.error();
    auto dataset = std::make_shared<const core::Dataset>(std::move(d).value());
    const std::size_t points = dataset->cloud.pointCount();
    const std::vector<std::uint64_t> pixels = mapPixelCounts(*dataset);
    std::string glf = options.glf, slf = options.slf;
    if (packet && (existsQuietly(packet->glf) || existsQuietly(packet->slf))) {
      glf = packet->glf;
      slf = packet->slf;
    }
    std::optional<annotation::Annotation> a;
    if (!glf.empty()) {
      auto l = io::readLabelling(glf, slf, points, pixels);
      if (!l) return l.error();
      auto fromFiles = annotation::Annotation::fromLabelling(std::move(l).value(), points, pixels);
      if (!fromFiles) return fromFiles.error();
      a.emplace(std::move(fromFiles).value());
    } else {
      a.emplace(points, pixels);
    }
    std::unique_ptr<Document> doc(new Document(loaded, std::move(dataset), std::move(*a)));
    doc->m_packet = packet;
    if (packet) {
      doc->m_journalPath = packet->journal;
    } else {
      doc->m_inputKey = inputKey(inputs);
      doc->m_journalPath =
          journalPathFor(inputs, options.stateFolder.empty() ? defaultStateFolder() : options.stateFolder,
                         options.journalPlace);
    }
    doc->readJournalFound();
    return doc;
  });
}

// ---------------------------------------------------------------- journal

io::JournalBase Document::journalBase() const {
  io::JournalBase base = io::journalBaseOf(m_annotation);
  if (m_inputKey != 0) base.fingerprint ^= m_inputKey * 0x9E3779B97F4A7C15ull;  // the input's identity too
  return base;
}

void Document::readJournalFound() {
  if (!existsQuietly(m_journalPath)) return;
  auto j = io::readJournal(m_journalPath);
  if (!j) {
    m_journalProblem = j.error().describe();
  } else if (j.value().base != journalBase()) {
    m_journalProblem = m_journalPath + ": starts from another state than the one opened" +
                       (m_packet ? " (" + m_packet->glf + ")" : std::string(" (the input changed since)"));
  } else if (!j.value().changes.empty()) {
    m_pending = std::move(j).value();
  }
}

core::Result<std::size_t> Document::recover() {
  if (!m_pending) return std::size_t{0};
  auto n = io::replayJournal(m_annotation, *m_pending, journalBase());
  if (!n) return n.error();
  auto w = io::JournalWriter::resume(m_journalPath, *m_pending);
  if (!w) return w.error();
  m_journal = std::move(w).value();
  m_pending.reset();
  return n;
}

core::Status Document::startJournal(bool discardUnsaved) {
  if (m_journal) return {};
  if (m_pending && !discardUnsaved) {
    return refused(std::to_string(m_pending->changes.size()) +
                       " unsaved operations of an earlier session are in the journal: recover them first",
                   m_journalPath);
  }
  m_pending.reset();
  return beginJournal();
}

core::Status Document::beginJournal() {
  m_journal.reset();  // the old one is closed before it is replaced
  std::error_code ec;
  fs::create_directories(fs::path(m_journalPath).parent_path(), ec);  // the state folder; a failure shows below
  auto w = io::JournalWriter::begin(m_journalPath, journalBase());
  if (!w) return w.error();
  m_journal = std::move(w).value();
  m_journalWarning.clear();
  m_journalProblem.clear();
  return {};
}

void Document::journalChange(const annotation::ChangeNotice& notice) {
  if (auto saving = m_saving.lock()) saving->editedSince.emplace_back(*notice.change, notice.forward);
  std::optional<PreparedRecord> prepared = std::exchange(m_nextRecord, std::nullopt);
  if (!m_journal) return;
  const bool fits = prepared && notice.forward && !prepared->record.empty() &&
                    prepared->description == notice.change->description;
  if (auto s = fits ? m_journal->append(std::move(prepared->record)) : m_journal->append(*notice.change, notice.forward); !s) {
    // The records before this one are whole and recoverable; this and later ones are not in it.
    m_journalWarning = "the journal stopped at \"" + notice.change->description + "\" (" + s.error().describe() +
                       "): the work since is only in memory until it is saved";
    m_journal.reset();
  }
}

void Document::journalNextChangeAs(std::string description, io::ChangeBytes record) {
  m_nextRecord = PreparedRecord{std::move(description), std::move(record)};
}

void Document::forgetPreparedRecord() { m_nextRecord.reset(); }

core::Status Document::syncJournal() { return m_journal ? m_journal->sync() : core::Status{}; }

core::Status Document::discardJournal() {
  m_journal.reset();
  m_pending.reset();
  std::error_code ec;
  if (!fs::remove(m_journalPath, ec) && ec) return refused("cannot remove the journal: " + ec.message(), m_journalPath);
  return {};
}

// ---------------------------------------------------------------- files

// Geometry (Save As), annotation and a new, empty journal from the saved state replace the old
// files together (io/common/staged_files.h): a crash at any point of the save leaves the old set
// or, finished on the next open, the new one; never a GLF of one save with an SLF or a journal of
// another. Then the journal goes on in the new file.
core::Result<std::shared_ptr<Document::PendingSave>> Document::prepareSave(const std::string& saveAsPcf) {
  const std::string target = !saveAsPcf.empty() ? saveAsPcf : m_packet ? m_packet->glf : std::string();
  return guarded("saving", target, [&]() -> core::Result<std::shared_ptr<PendingSave>> {
    auto p = std::make_shared<PendingSave>();
    if (!saveAsPcf.empty()) {
      p->to = PacketPaths::of(saveAsPcf);
      p->saveAs = !(m_packet && fs::path(p->to.pcf).lexically_normal() == fs::path(m_packet->pcf).lexically_normal());
    } else if (m_packet) {
      p->to = *m_packet;
    } else {
      return refused("this is not a packet yet: Save As a .pcf first", m_inputs.front());
    }
    if (m_pending) return refused("the journal holds unsaved operations of an earlier session: recover them first", m_journalPath);
    if (p->saveAs) {
      if (auto s = io::checkOutput(saveAsPcf, m_inputs, {"packet", "pcf", true}); !s) return s.error();
    }
    p->dataset = m_dataset;
    p->labelling = m_annotation.toLabelling();
    p->base = io::journalBaseOf(m_annotation);
    p->changeCount = m_annotation.changeCount();
    p->inputs = m_inputs;
    m_saving = p;
    return p;
  });
}

core::Status Document::writeSave(PendingSave& p) {
  return guarded("saving", p.saveAs ? p.to.pcf : p.to.glf, [&]() -> core::Status {
    io::StagedFileSet set;
    set.nameRecordAfter(p.to.pcf);
    if (p.saveAs) {
      if (auto s = io::stagePacket(p.to.pcf, *p.dataset, set); !s) return s;
    }
    if (auto s = io::stageLabelling(p.to.glf, p.to.slf, p.labelling, set); !s) return s;
    if (auto j = io::JournalWriter::begin(set.stage(p.to.journal), p.base); !j) return j.error();
    if (auto s = set.commit(); !s) return s;
    p.written = true;
    return core::Status{};
  });
}

core::Status Document::finishSave(PendingSave& p) {
  m_saving.reset();
  if (!p.written) return refused("the save was not written", p.to.glf);
  const bool editedMeanwhile = m_annotation.changeCount() != p.changeCount;
  const std::string oldJournal = m_journalPath;
  // The files hold the state taken; the new journal starts from it (a failed journal resumes).
  if (!editedMeanwhile) m_annotation.markClean();
  if (auto s = moveJournalTo(p.to); !s) return s;
  for (const auto& [change, forward] : p.editedSince) {
    if (auto s = m_journal->append(change, forward); !s) return s;  // the edits since, recoverable
  }
  if (p.saveAs) {
    m_packet = p.to;
    if (oldJournal != m_journalPath) std::remove(oldJournal.c_str());  // its work is in the new packet and journal
  }
  if (editedMeanwhile) {
    return refused("the annotation was edited while it was being saved: the files hold it as it was, save again",
                   p.to.glf);
  }
  return core::Status{};
}

core::Status Document::moveJournalTo(const PacketPaths& to) {
  m_journal.reset();
  m_journalPath = to.journal;
  m_inputKey = 0;  // a packet's journal starts from its saved annotation alone
  m_journalWarning.clear();
  auto written = io::readJournal(to.journal);
  if (!written) return written.error();
  auto resumed = io::JournalWriter::resume(to.journal, written.value());
  if (!resumed) return resumed.error();
  m_journal = std::move(resumed).value();
  return {};
}

core::Status Document::saveNow(const std::string& saveAsPcf) {
  auto p = prepareSave(saveAsPcf);
  if (!p) return p.error();
  if (auto s = writeSave(*p.value()); !s) return s;
  return finishSave(*p.value());
}

core::Status Document::save() { return saveNow({}); }

core::Status Document::saveAs(const std::string& pcf) {
  if (pcf.empty()) return refused("Save As needs the packet's .pcf path");
  return saveNow(pcf);
}

core::Status Document::importLabelling(const std::string& glf, const std::string& slf) {
  return guarded("importing", glf, [&]() -> core::Status {
    auto l = io::readLabelling(glf, slf, m_dataset->cloud.pointCount(), mapPixelCounts(*m_dataset));
    if (!l) return l.error();
    return m_annotation.replaceAll(std::move(l).value());
  });
}

core::Status Document::exportAs(const std::string& format, const std::string& path,
                                const annotation::ExportOptions& options) {
  return guarded("exporting", path, [&]() -> core::Status {
    std::vector<std::string> protectedFiles = m_inputs;
    if (m_packet) protectedFiles.push_back(m_packet->pcf);
    if (auto s = io::checkLabelsOutput(format, path, protectedFiles); !s) return s;  // never over the work
    if (auto s = io::writeLabels(format, path, *m_dataset, m_annotation, options); !s) return s;
    m_lastExport = LastExport{format, path, options};
    return core::Status{};
  });
}

core::Status Document::exportAgain() {
  if (!m_lastExport) return refused("nothing exported yet: export as first");
  return exportAs(m_lastExport->format, m_lastExport->path, m_lastExport->options);
}

// ---------------------------------------------------------------- the temporary selection

void Document::select(TemporarySelection result, selection::CombineMode mode) {
  if (mode == selection::CombineMode::Replace) {
    m_selection = {};  // the old points go before the new ones come in
    m_selection = std::move(result);
  } else {
    m_selection = combine(m_selection, result, mode);
  }
  m_selectionListeners.notify(m_selection);
}

void Document::replaceSelection(std::span<const std::uint32_t> points) {
  m_selection.pixels.clear();
  std::vector<std::uint32_t>& mine = m_selection.points;
  if (points.size() > mine.capacity()) {
    mine.clear();  // its old points are not copied into the larger block
    mine.reserve(std::max(points.size(), mine.capacity() * 3 / 2));
  }
  mine.assign(points.begin(), points.end());
  m_selectionListeners.notify(m_selection);
}

void Document::clearSelection() {
  if (m_selection.empty()) return;
  m_selection = {};
  m_selectionListeners.notify(m_selection);
}

core::Result<annotation::AddReport> Document::addSelectionTo(std::uint32_t id) {
  return m_annotation.add(id, m_selection.points, m_selection.pixels);
}

core::Result<std::uint32_t> Document::addSelectionToNewGroup(std::string name, std::string label,
                                                             std::size_t* refusedLocked) {
  annotation::NewGroup g;
  g.attributes.name = std::move(name);
  g.attributes.label = std::move(label);
  g.attributes.colour = annotation::defaultColour(m_annotation.nextGroupId());
  g.points = m_selection.points;
  g.pixels = m_selection.pixels;
  const std::string what = "new group" + (g.attributes.label.empty() ? "" : " " + g.attributes.label);
  auto ids = m_annotation.createGroups(std::span<const annotation::NewGroup>(&g, 1),
                                       "add " + std::to_string(g.points.size() + g.pixels.size()) + " to a " + what,
                                       refusedLocked);
  if (!ids) return ids.error();
  return ids.value().front();
}

core::Result<std::uint32_t> Document::addSelectionAsNewInstance(const std::string& label, std::size_t* refusedLocked) {
  std::size_t instances = 0;
  for (const auto& [id, g] : m_annotation.groups()) instances += g.attributes.label == label;
  return addSelectionToNewGroup(label + " " + std::to_string(instances + 1), label, refusedLocked);
}

core::Result<std::uint32_t> Document::addSelectionToLastLabelled(const std::string& label, std::size_t* refusedLocked) {
  const auto& groups = m_annotation.groups();
  const auto last = std::find_if(groups.rbegin(), groups.rend(),
                                 [&](const auto& entry) { return entry.second.attributes.label == label; });
  if (last == groups.rend()) return addSelectionAsNewInstance(label, refusedLocked);
  auto report = addSelectionTo(last->first);
  if (!report) return report.error();
  if (refusedLocked) *refusedLocked = report.value().refusedLocked;
  return last->first;
}

core::Result<std::size_t> Document::removeSelectionFromGroups(std::size_t* refusedLocked) {
  return m_annotation.removeFromGroups(m_selection.points, m_selection.pixels, refusedLocked);
}

}  // namespace pcan::document
