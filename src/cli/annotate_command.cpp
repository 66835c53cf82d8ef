// pcannotate annotate INPUT... --ops FILE [--save | --save-as PCF] | --recover, and pcannotate
// replay ANNOTATION JOURNAL: an annotation edited headlessly through the document the window
// drives (document/document.h, docs/annotate.md), journaled as the window journals it.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/annotated_input.h"
#include "document/dataset_loading.h"
#include "cli/commands.h"
#include "cli/ops_script.h"
#include "cli/report.h"
#include "io/annotation/journal.h"

namespace pcan::cli {

namespace {

struct AnnotateOptions {
  std::vector<std::string> inputs;
  std::string ops, journal, saveAs, packet;  // packet: replay's
  bool save = false, recover = false, discard = false, quiet = false;
};

core::Result<std::unique_ptr<document::Document>> openDocument(const std::vector<std::string>& inputs) {
  document::LoadOptions load;
  load.normals = document::NormalsOnLoad::WhenMissing;  // the object and normal-growing tools need them
  return openAnnotated(inputs, load);
}

// --save or --save-as at the end; without either the work stays in the journal.
int saveAtTheEnd(document::Document& doc, const AnnotateOptions& o) {
  if (!o.saveAs.empty()) {
    if (auto saved = doc.saveAs(o.saveAs); !saved) return reportError(saved.error());
  } else if (o.save) {
    if (auto saved = doc.save(); !saved) return reportError(saved.error());
  } else {
    if (doc.modified() && !o.quiet) {
      std::printf("not saved: the changes are in %s (annotate --recover%s saves them)\n", doc.journalPath().c_str(),
                  doc.packet() ? "" : " --save-as FILE.pcf");
    }
    return 0;
  }
  if (!o.quiet) std::printf("saved %s and %s\n", doc.packet()->glf.c_str(), doc.packet()->slf.c_str());
  return 0;
}

int runAnnotate(const AnnotateOptions& o) {
  if (o.recover == !o.ops.empty()) {
    std::fprintf(stderr, "pcannotate: annotate takes --ops FILE or --recover\n");
    return 2;
  }
  if (o.save && !o.saveAs.empty()) {
    std::fprintf(stderr, "pcannotate: --save and --save-as exclude each other\n");
    return 2;
  }
  if (!o.saveAs.empty()) {
    if (int refused = refuseBadOutput(o.saveAs, o.inputs, {"packet", "pcf", true})) return refused;
  }
  auto opened = openDocument(o.inputs);
  if (!opened) return reportError(opened.error());
  document::Document& doc = *opened.value();
  if (o.save && !doc.packet()) {
    std::fprintf(stderr, "pcannotate: %s is not a packet: --save-as FILE.pcf makes one\n", o.inputs[0].c_str());
    return 2;
  }
  if (!doc.journalProblem().empty() && !o.discard) {
    std::fprintf(stderr, "pcannotate: %s (--discard-journal starts a new one)\n", doc.journalProblem().c_str());
    return 1;
  }
  if (o.recover) {
    if (doc.recoverable() == 0) {
      std::printf("nothing to recover\n");
      return 0;
    }
    auto n = doc.recover();
    if (!n) return reportError(n.error());
    std::printf("recovered %zu operations\n", n.value());
    if (o.saveAs.empty() && doc.packet()) {
      AnnotateOptions saving = o;
      saving.save = true;  // a packet's recovery is saved in place, as before
      return saveAtTheEnd(doc, saving);
    }
    return saveAtTheEnd(doc, o);
  }
  if (auto j = doc.startJournal(o.discard); !j) return reportError(j.error());
  if (auto r = runOpsScript(doc, o.ops, o.quiet); !r) return reportError(r.error());
  if (!doc.journalWarning().empty()) std::fprintf(stderr, "pcannotate: warning: %s\n", doc.journalWarning().c_str());
  return saveAtTheEnd(doc, o);
}

int runReplay(const AnnotateOptions& o) {
  document::LoadOptions load;
  load.normals = document::NormalsOnLoad::Skip;  // a replay needs no normals
  auto opened = openPacket(o.packet, load);
  if (!opened) return reportError(opened.error());
  document::Document& doc = *opened.value();
  auto j = io::readJournal(o.journal);
  if (!j) return reportError(j.error());
  auto n = io::replayJournal(doc.annotation(), j.value());
  if (!n) return reportError(n.error());
  if (auto saved = doc.save(); !saved) return reportError(saved.error());
  std::printf("replayed %zu operations", n.value());
  if (j.value().droppedBytes > 0) {
    std::printf("; dropped %llu bytes (%s)", static_cast<unsigned long long>(j.value().droppedBytes),
                j.value().dropReason.c_str());
  }
  std::printf("; saved %s and %s\n", doc.packet()->glf.c_str(), doc.packet()->slf.c_str());
  return 0;
}

}  // namespace

void addAnnotateCommands(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<AnnotateOptions>();
  CLI::App* annotate = app.add_subcommand("annotate", "Edit the annotation of a scan or a packet with a script of operations");
  annotate->add_option("inputs", o->inputs,
                       "A packet's PCF (its annotation is room.glf + room.slf), a PLY, or PTX files (one dataset)")
      ->required();
  annotate->add_option("--ops", o->ops, "Script of operations, one per line (docs/annotate.md)");
  annotate->add_flag("--save", o->save, "Save a packet's annotation at the end (else the work stays in the journal)");
  annotate->add_option("--save-as", o->saveAs, "Save the work as a new packet FILE.pcf at the end");
  annotate->add_flag("--recover", o->recover, "Replay the journal a crashed session left (a packet's is saved)");
  annotate->add_flag("--discard-journal", o->discard, "Start a new journal even if the old one holds unsaved work");
  annotate->add_flag("-q,--quiet", o->quiet, "Print nothing but errors");
  annotate->callback([o, &exitCode] { exitCode = runAnnotate(*o); });

  CLI::App* replay = app.add_subcommand("replay", "Apply a journal to an annotation and save it");
  replay->add_option("annotation", o->packet, "The packet's PCF or GLF")->required();
  replay->add_option("journal", o->journal, "The journal (room.journal)")->required();
  replay->callback([o, &exitCode] { exitCode = runReplay(*o); });
}

}  // namespace pcan::cli
