#include "session/annotation_session.h"

#include <filesystem>

#include "io/annotation/label_exports.h"
#include "io/packet/labelling_files.h"

namespace pcan::session {

namespace {

std::vector<std::uint64_t> mapPixelCounts(const core::Dataset& d) {
  std::vector<std::uint64_t> counts;
  for (const core::PanoramicMap& m : d.maps) counts.push_back(m.pixelCount());
  return counts;
}

}  // namespace

AnnotationPaths AnnotationPaths::of(const std::string& packetOrGlf) {
  std::filesystem::path p(packetOrGlf);
  const auto with = [&](const char* extension) { return std::filesystem::path(p).replace_extension(extension).string(); };
  return {with(".pcf"), with(".glf"), with(".slf"), with(".journal")};
}

AnnotationSession::AnnotationSession(AnnotationSession&&) noexcept = default;
AnnotationSession& AnnotationSession::operator=(AnnotationSession&&) noexcept = default;
AnnotationSession::~AnnotationSession() = default;

core::Result<AnnotationSession> AnnotationSession::open(const std::string& packet, const io::LoadOptions& load) {
  // Only a packet carries an annotation; another file is not silently swapped for a .pcf beside it.
  const std::string extension = std::filesystem::path(packet).extension().string();
  if (extension != ".pcf" && extension != ".glf") {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "this needs a packet's .pcf (with its .glf + .slf annotation); make one with "
                           "`pcannotate convert " + packet + " -o NAME.pcf`",
                           packet);
  }
  AnnotationSession s;
  s.m_paths = AnnotationPaths::of(packet);
  auto d = io::loadDataset({s.m_paths.pcf}, load);
  if (!d) return d.error();
  s.m_dataset = std::move(d).value();
  const std::size_t points = s.m_dataset.cloud.pointCount();
  const std::vector<std::uint64_t> pixels = mapPixelCounts(s.m_dataset);
  namespace fs = std::filesystem;
  if (fs::exists(s.m_paths.glf) || fs::exists(s.m_paths.slf)) {
    auto l = io::readLabelling(s.m_paths.glf, s.m_paths.slf, points, pixels);
    if (!l) return l.error();
    auto a = annotation::Annotation::fromLabelling(std::move(l).value(), points, pixels);
    if (!a) return a.error();
    s.m_annotation = std::make_unique<annotation::Annotation>(std::move(a).value());
  } else {
    s.m_annotation = std::make_unique<annotation::Annotation>(points, pixels);
  }
  if (fs::exists(s.m_paths.journal)) {
    auto j = io::readJournal(s.m_paths.journal);
    if (!j) {
      s.m_journalProblem = j.error().describe();
    } else if (j.value().base != io::journalBaseOf(*s.m_annotation)) {
      s.m_journalProblem = s.m_paths.journal + ": starts from another state than " + s.m_paths.glf + " holds";
    } else if (!j.value().changes.empty()) {
      s.m_pending = std::move(j).value();
    }
  }
  return s;
}

core::Result<std::size_t> AnnotationSession::recover() {
  if (!m_pending) return std::size_t{0};
  auto n = io::replayJournal(*m_annotation, *m_pending);
  if (!n) return n.error();
  auto w = io::JournalWriter::resume(m_paths.journal, *m_pending);
  if (!w) return w.error();
  m_journal = std::move(w).value();
  m_pending.reset();
  m_modified = n.value() > 0;
  attachJournal();
  return n;
}

core::Status AnnotationSession::startJournal(bool discardUnsaved) {
  if (m_journal) return {};
  if (m_pending && !discardUnsaved) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           std::to_string(m_pending->changes.size()) +
                               " unsaved operations of an earlier session are in the journal: recover them first",
                           m_paths.journal);
  }
  auto w = io::JournalWriter::begin(m_paths.journal, io::journalBaseOf(*m_annotation));
  if (!w) return w.error();
  m_journal = std::move(w).value();
  m_pending.reset();
  attachJournal();
  return {};
}

void AnnotationSession::attachJournal() {
  m_annotation->setChangeSink([this](const annotation::Change& c, bool forward) {
    m_modified = true;
    if (auto s = m_journal->append(c, forward); !s && m_journalError) m_journalError = s;
  });
}

core::Status AnnotationSession::save() {
  if (!m_journalError) return m_journalError;  // the journal failed: say so rather than pretend
  if (m_pending) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "the journal holds unsaved operations of an earlier session: recover them first",
                           m_paths.journal);
  }
  if (auto s = io::writeLabelling(m_paths.glf, m_paths.slf, m_annotation->toLabelling()); !s) return s;
  m_modified = false;
  m_journal.reset();  // the old one is closed before it is replaced
  auto w = io::JournalWriter::begin(m_paths.journal, io::journalBaseOf(*m_annotation));
  if (!w) return w.error();
  m_journal = std::move(w).value();
  attachJournal();
  return {};
}

core::Status AnnotationSession::import(const std::string& glf, const std::string& slf) {
  auto l = io::readLabelling(glf, slf, m_dataset.cloud.pointCount(), mapPixelCounts(m_dataset));
  if (!l) return l.error();
  return m_annotation->replaceAll(std::move(l).value());
}

core::Status AnnotationSession::exportAs(const std::string& format, const std::string& path,
                                         const annotation::ExportOptions& options) {
  if (auto s = io::checkLabelsOutput(format, path, {m_paths.pcf}); !s) return s;  // never over the packet
  if (auto s = io::writeLabels(format, path, m_dataset, *m_annotation, options); !s) return s;
  m_lastExport = LastExport{format, path, options};
  return {};
}

core::Status AnnotationSession::exportAgain() {
  if (!m_lastExport) return core::makeError(core::ErrorCode::InvalidArgument, "nothing exported yet: export as first");
  return io::writeLabels(m_lastExport->format, m_lastExport->path, m_dataset, *m_annotation, m_lastExport->options);
}

core::Status AnnotationSession::syncJournal() { return m_journal ? m_journal->sync() : core::Status{}; }

}  // namespace pcan::session
