#include "cli/report.h"

#include <cstdio>

namespace pcan::cli {

int reportError(const core::Error& error, TerminalProgress* progress) {
  if (progress) progress->finish();
  std::fprintf(stderr, "pcannotate: %s\n", error.describe().c_str());
  return 1;
}

int refuseBadOutput(const std::string& output, const std::vector<std::string>& inputs, const io::OutputRule& rule) {
  auto s = io::checkOutput(output, inputs, rule);
  if (s) return 0;
  std::fprintf(stderr, "pcannotate: %s\n", s.error().describe().c_str());
  return s.error().code == core::ErrorCode::InvalidArgument ? 2 : 1;
}

}  // namespace pcan::cli
