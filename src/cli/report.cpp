#include "cli/report.h"

#include <cstdio>

namespace pcan::cli {

int reportError(const core::Error& error, TerminalProgress* progress) {
  if (progress) progress->finish();
  std::fprintf(stderr, "pcannotate: %s\n", error.describe().c_str());
  return 1;
}

int reportOutputCheck(const core::Status& check) {
  if (check) return 0;
  std::fprintf(stderr, "pcannotate: %s\n", check.error().describe().c_str());
  return check.error().code == core::ErrorCode::InvalidArgument ? 2 : 1;
}

}  // namespace pcan::cli
