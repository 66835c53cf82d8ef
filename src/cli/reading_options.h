#pragma once
// How `info` and `convert` read what they are given: the options they share, added to a command
// once and passed on to the loader.

#include <CLI/CLI.hpp>
#include <string>

#include "document/dataset_loading.h"

namespace pcan::cli {

struct ReadingOptions {
  bool dropInvalid = false;  // NaN points, and text lines that do not fit their columns
  bool partial = false;      // PTX scans cut short
  std::string columns;       // text files' columns, instead of guessing

  void applyTo(document::LoadOptions& load) const {
    load.dropNonFinite = dropInvalid;
    load.columns = columns;
    load.partial = partial;
  }
};

void addReadingOptions(CLI::App& cmd, ReadingOptions& options);

}  // namespace pcan::cli
