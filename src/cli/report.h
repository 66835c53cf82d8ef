#pragma once
// How every pcannotate sub-command reports a failure: one line on stderr in the project's message
// grammar, after erasing the progress bar.

#include "cli/terminal_progress.h"
#include <string>
#include <vector>

#include "core/error.h"
#include "io/common/output_check.h"

namespace pcan::cli {

// Prints "pcannotate: <file:line: message>" and returns 1, the exit status for bad input or a
// failed write.
int reportError(const core::Error& error, TerminalProgress* progress = nullptr);

// An output check (io/common/output_check.h) reported the same way: 0 when the output is fine, else
// the exit status after the message (2 for a refused output, 1 for a folder that cannot be written).
[[nodiscard]] int reportOutputCheck(const core::Status& check);
[[nodiscard]] inline int refuseBadOutput(const std::string& output, const std::vector<std::string>& inputs,
                                         const io::OutputRule& rule) {
  return reportOutputCheck(io::checkOutput(output, inputs, rule));
}

}  // namespace pcan::cli
