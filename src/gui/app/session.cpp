#include "gui/app/session.h"

namespace pcan::gui {

Session::Session(QObject* parent) : QObject(parent) {}

Session::~Session() {
  // No signals from here: whoever listened may be half destroyed by now.
  if (m_document) {
    m_document->annotation().unsubscribe(m_annotationToken);
    m_document->unsubscribeSelection(m_selectionToken);
  }
}

void Session::replace(std::unique_ptr<document::Document> document) {
  if (m_document) {
    m_document->annotation().unsubscribe(m_annotationToken);
    m_document->unsubscribeSelection(m_selectionToken);
  }
  std::unique_ptr<document::Document> old = std::move(m_document);
  m_document = std::move(document);
  m_previousSelection = m_currentSelection = {};
  m_modified = false;
  if (m_document) {
    m_annotationToken = m_document->annotation().subscribe([this](const annotation::ChangeNotice& notice) {
      emit annotationChanged(notice);
      refreshModified();
    });
    m_selectionToken = m_document->subscribeSelection([this](const document::TemporarySelection& s) {
      m_previousSelection = std::move(m_currentSelection);
      m_currentSelection = s;
      emit selectionChanged();
    });
    m_currentSelection = m_document->selection();
  }
  emit documentReplaced();
  emit modifiedChanged(false);
  // `old` closes here, after every view has dropped its pointers into it.
}

void Session::setTool(SelectionTool tool) {
  if (tool == m_tool) return;
  m_tool = tool;
  emit toolChanged();
}

void Session::setGroupColours(GroupColours colours) {
  m_groupColours = std::move(colours);
  emit groupColoursChanged();
}

void Session::refreshModified() {
  const bool now = m_document && m_document->modified();
  if (now == m_modified) return;
  m_modified = now;
  emit modifiedChanged(now);
}

}  // namespace pcan::gui
