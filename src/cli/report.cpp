#include "cli/report.h"

#include <cstdio>

namespace pcan::cli {

int reportError(const core::Error& error, TerminalProgress* progress) {
  if (progress) progress->finish();
  std::fprintf(stderr, "pcannotate: %s\n", error.describe().c_str());
  return 1;
}

}  // namespace pcan::cli
