#pragma once
// How every pcannotate sub-command reports a failure: one line on stderr in the project's message
// grammar, after erasing the progress bar.

#include "cli/terminal_progress.h"
#include "core/error.h"

namespace pcan::cli {

// Prints "pcannotate: <file:line: message>" and returns 1, the exit status for bad input or a
// failed write.
int reportError(const core::Error& error, TerminalProgress* progress = nullptr);

}  // namespace pcan::cli
