#pragma once
// The input of a command that works on a cloud and its annotation, opened as a document
// (document/document.h): any input it reads; a packet comes with its GLF/SLF annotation (if any),
// anything else with an empty one.

#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "document/dataset_loading.h"
#include "document/document.h"

namespace pcan::cli {

[[nodiscard]] core::Result<std::unique_ptr<document::Document>> openAnnotated(const std::vector<std::string>& inputs,
                                                                            const document::LoadOptions& load);
// Only a packet, for commands whose point is its saved annotation (labels, segment fit): another
// input is refused with how to make a packet of it.
[[nodiscard]] core::Result<std::unique_ptr<document::Document>> openPacket(const std::string& path,
                                                                         const document::LoadOptions& load);

}  // namespace pcan::cli
