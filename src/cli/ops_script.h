#pragma once
// The annotate script (docs/annotate.md): one operation per line, the operations the GUI issues,
// run on an AnnotationSession (so journaled as they go). `pcannotate annotate PACKET --ops FILE`.

#include <string>

#include "core/error.h"
#include "session/annotation_session.h"

namespace pcan::cli {

// Runs every line of the script at `path`; stops at the first line that fails, with an error
// naming the file and line. Prints what each line did unless quiet.
[[nodiscard]] core::Status runOpsScript(session::AnnotationSession& session, const std::string& path, bool quiet);

}  // namespace pcan::cli
