#pragma once
// The input of a command that works on a cloud and its annotation (segment planes, render): a
// packet's PCF opens as a session (its GLF/SLF annotation, if any), anything else loads as a
// dataset with an empty annotation. Held as loaded, not copied.

#include <optional>
#include <string>
#include <vector>

#include "annotation/annotation.h"
#include "core/dataset.h"
#include "core/error.h"
#include "io/dataset_io.h"
#include "session/annotation_session.h"

namespace pcan::cli {

class AnnotatedInput {
 public:
  [[nodiscard]] static core::Result<AnnotatedInput> open(const std::vector<std::string>& inputs,
                                                         const io::LoadOptions& load);

  [[nodiscard]] const core::Dataset& dataset() const { return m_session ? m_session->dataset() : m_dataset; }
  [[nodiscard]] annotation::Annotation& annotation() { return m_session ? m_session->annotation() : *m_annotation; }
  [[nodiscard]] bool isPacket() const { return m_session.has_value(); }

 private:
  std::optional<session::AnnotationSession> m_session;
  core::Dataset m_dataset;                               // when not a packet
  std::optional<annotation::Annotation> m_annotation;    // when not a packet
};

}  // namespace pcan::cli
