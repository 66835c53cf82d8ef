#pragma once
// The annotate script (docs/annotate.md): one operation per line, the operations the window
// issues, run on a Document (so journaled as they go, and with its indexes kept between lines).
// `pcannotate annotate INPUT... --ops FILE`.

#include <string>

#include "core/error.h"
#include "document/document.h"

namespace pcan::cli {

// Runs every line of the script at `path`; stops at the first line that fails, with an error
// naming the file and line. Prints what each line did unless quiet.
[[nodiscard]] core::Status runOpsScript(document::Document& document, const std::string& path, bool quiet);

}  // namespace pcan::cli
