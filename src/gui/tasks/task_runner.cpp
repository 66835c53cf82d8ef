#include "gui/tasks/task_runner.h"

#include <QCoreApplication>
#include <algorithm>

namespace pcan::gui {

void TaskProgress::report(double fraction, std::string_view message) {
  m_fraction = std::clamp(fraction, 0.0, 1.0);
  std::lock_guard lock(m_mutex);
  m_message.assign(message);
}

std::string TaskProgress::message() const {
  std::lock_guard lock(m_mutex);
  return m_message;
}

TaskRunner::TaskRunner(QObject* parent) : QObject(parent) {
  // Four times a second: each report repaints the status bar, which in a window holding an OpenGL
  // view means composing the window again (tens of milliseconds with software OpenGL).
  m_poll.setInterval(250);
  connect(&m_poll, &QTimer::timeout, this, &TaskRunner::poll);
}

TaskRunner::~TaskRunner() {
  cancel();
  if (m_thread) m_thread->wait();
}

void TaskRunner::launch(const QString& title, std::shared_ptr<TaskProgress> progress, std::function<void()> work,
                        std::function<void()> done) {
  m_progress = std::move(progress);
  m_done = std::move(done);
  m_thread = QThread::create(std::move(work));
  connect(m_thread, &QThread::finished, this, [this] {
    m_poll.stop();
    m_thread->deleteLater();
    m_thread = nullptr;
    std::function<void()> apply = std::move(m_done);
    m_done = nullptr;
    m_progress.reset();
    emit finished();
    apply();  // after finished: `done` may start the next job
  });
  m_clock.start();
  m_poll.start();
  emit started(title);
  m_thread->start();
}

void TaskRunner::cancel() {
  if (m_progress) m_progress->requestCancel();
}

void TaskRunner::wait() {
  // A job's `done` may start the next one (plane detection, then applying its planes): wait for
  // the last.
  while (m_thread) {
    m_thread->wait();
    // Deliver the queued finished() now, as the event loop would.
    QCoreApplication::sendPostedEvents(this);
    QCoreApplication::sendPostedEvents(nullptr, QEvent::MetaCall);
  }
}

void TaskRunner::poll() {
  if (!m_progress) return;
  const double f = m_progress->fraction();
  const double elapsed = static_cast<double>(m_clock.elapsed()) / 1000;
  // The time left from the pace so far, once there is a pace to go by.
  const double left = f > 0.02 && elapsed > 1 ? elapsed * (1 - f) / f : -1;
  emit progressed(f, QString::fromStdString(m_progress->message()), left);
}

}  // namespace pcan::gui
