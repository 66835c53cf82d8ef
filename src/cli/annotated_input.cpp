#include "document/dataset_loading.h"
#include "cli/annotated_input.h"

namespace pcan::cli {

core::Result<std::unique_ptr<document::Document>> openAnnotated(const std::vector<std::string>& inputs,
                                                                const document::LoadOptions& load) {
  document::OpenOptions options;
  options.load = load;
  return document::Document::open(inputs, options);
}

core::Result<std::unique_ptr<document::Document>> openPacket(const std::string& path, const document::LoadOptions& load) {
  // Only a packet carries an annotation; another file is not silently swapped for a .pcf beside it.
  if (!document::packetOf({path})) {
    return core::makeError(core::ErrorCode::InvalidArgument,
                           "this needs a packet's .pcf (with its .glf + .slf annotation); make one with "
                           "`pcannotate convert " + path + " -o NAME.pcf`",
                           path);
  }
  return openAnnotated({path}, load);
}

}  // namespace pcan::cli
