#include "cli/annotated_input.h"

#include <filesystem>

namespace pcan::cli {

core::Result<AnnotatedInput> AnnotatedInput::open(const std::vector<std::string>& inputs, const io::LoadOptions& load) {
  AnnotatedInput in;
  if (inputs.size() == 1 && std::filesystem::path(inputs[0]).extension() == ".pcf") {
    auto s = session::AnnotationSession::open(inputs[0], load);
    if (!s) return s.error();
    in.m_session.emplace(std::move(s).value());
    return in;
  }
  auto d = io::loadDataset(inputs, load);
  if (!d) return d.error();
  in.m_dataset = std::move(d).value();
  std::vector<std::uint64_t> pixels;
  for (const core::PanoramicMap& m : in.m_dataset.maps) pixels.push_back(m.pixelCount());
  in.m_annotation.emplace(in.m_dataset.cloud.pointCount(), pixels);
  return in;
}

}  // namespace pcan::cli
