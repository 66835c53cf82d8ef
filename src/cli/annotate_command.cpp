// pcannotate annotate PACKET --ops FILE [--save] | --recover, and pcannotate replay ANNOTATION
// JOURNAL: the annotation of a packet edited headlessly, journaled as the GUI journals it
// (session/annotation_session.h, docs/annotate.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/ops_script.h"
#include "cli/report.h"
#include "io/annotation/journal.h"
#include "session/annotation_session.h"

namespace pcan::cli {

namespace {

struct AnnotateOptions {
  std::string packet, ops, journal;
  bool save = false, recover = false, discard = false, quiet = false;
};

core::Result<session::AnnotationSession> openSession(const AnnotateOptions& o) {
  io::LoadOptions load;
  load.normals = io::NormalsOnLoad::WhenMissing;  // the object and normal-growing tools need them
  return session::AnnotationSession::open(o.packet, load);
}

int runAnnotate(const AnnotateOptions& o) {
  if (o.recover == !o.ops.empty()) {
    std::fprintf(stderr, "pcannotate: annotate takes --ops FILE or --recover\n");
    return 2;
  }
  auto s = openSession(o);
  if (!s) return reportError(s.error());
  session::AnnotationSession& session = s.value();
  if (!session.journalProblem().empty() && !o.discard) {
    std::fprintf(stderr, "pcannotate: %s (--discard-journal starts a new one)\n", session.journalProblem().c_str());
    return 1;
  }
  if (o.recover) {
    if (session.recoverable() == 0) {
      std::printf("nothing to recover\n");
      return 0;
    }
    auto n = session.recover();
    if (!n) return reportError(n.error());
    if (auto saved = session.save(); !saved) return reportError(saved.error());
    std::printf("recovered %zu operations; saved %s and %s\n", n.value(), session.paths().glf.c_str(),
                session.paths().slf.c_str());
    return 0;
  }
  if (auto j = session.startJournal(o.discard); !j) return reportError(j.error());
  if (auto r = runOpsScript(session, o.ops, o.quiet); !r) return reportError(r.error());
  if (o.save) {
    if (auto saved = session.save(); !saved) return reportError(saved.error());
  } else if (session.modified() && !o.quiet) {
    std::printf("not saved: the changes are in %s (annotate --recover saves them)\n", session.paths().journal.c_str());
  }
  return 0;
}

int runReplay(const AnnotateOptions& o) {
  auto s = openSession(o);
  if (!s) return reportError(s.error());
  auto j = io::readJournal(o.journal);
  if (!j) return reportError(j.error());
  auto n = io::replayJournal(s.value().annotation(), j.value());
  if (!n) return reportError(n.error());
  if (auto saved = s.value().save(); !saved) return reportError(saved.error());
  std::printf("replayed %zu operations", n.value());
  if (j.value().droppedBytes > 0) {
    std::printf("; dropped %llu bytes (%s)", static_cast<unsigned long long>(j.value().droppedBytes),
                j.value().dropReason.c_str());
  }
  std::printf("; saved %s and %s\n", s.value().paths().glf.c_str(), s.value().paths().slf.c_str());
  return 0;
}

}  // namespace

void addAnnotateCommands(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<AnnotateOptions>();
  CLI::App* annotate = app.add_subcommand("annotate", "Edit a packet's annotation with a script of operations");
  annotate->add_option("packet", o->packet, "The packet's PCF (room.pcf; its annotation is room.glf + room.slf)")
      ->required();
  annotate->add_option("--ops", o->ops, "Script of operations, one per line (docs/annotate.md)");
  annotate->add_flag("--save", o->save, "Save the annotation at the end (else the work stays in the journal)");
  annotate->add_flag("--recover", o->recover, "Replay the journal a crashed session left, and save");
  annotate->add_flag("--discard-journal", o->discard, "Start a new journal even if the old one holds unsaved work");
  annotate->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  annotate->callback([o, &exitCode] { exitCode = runAnnotate(*o); });

  CLI::App* replay = app.add_subcommand("replay", "Apply a journal to an annotation and save it");
  replay->add_option("annotation", o->packet, "The packet's PCF or GLF")->required();
  replay->add_option("journal", o->journal, "The journal (room.journal)")->required();
  replay->callback([o, &exitCode] { exitCode = runReplay(*o); });
}

}  // namespace pcan::cli
