#pragma once
// TaskRunner: long work (opening, saving, exporting, plane detection) on a worker thread, one job
// at a time, with progress, the time left and Cancel, while the window keeps drawing and answering
// (issue 14). The work gets a core::ProgressSink; its result comes back to the window's thread,
// where `done` applies it (to the document, which lives there) as one step.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QThread>
#include <QTimer>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/progress.h"

namespace pcan::gui {

// What a worker reports, read by the window's timer four times a second (never a signal per
// report: a loader reports thousands of times a second).
class TaskProgress final : public core::ProgressSink {
 public:
  void report(double fraction, std::string_view message) override;
  [[nodiscard]] bool isCancelRequested() const override { return m_cancel.load(); }
  void requestCancel() { m_cancel = true; }
  [[nodiscard]] double fraction() const { return m_fraction.load(); }
  [[nodiscard]] std::string message() const;

 private:
  std::atomic<double> m_fraction{0};
  std::atomic<bool> m_cancel{false};
  mutable std::mutex m_mutex;
  std::string m_message;
};

class TaskRunner : public QObject {
  Q_OBJECT
 public:
  explicit TaskRunner(QObject* parent = nullptr);
  ~TaskRunner() override;  // cancels a running job and waits for it

  [[nodiscard]] bool busy() const { return m_thread != nullptr; }

  // Runs work(progress) on a worker; done(result) on this object's thread once it ends. Refused
  // (false) while another job runs.
  template <typename R>
  bool start(const QString& title, std::function<R(core::ProgressSink&)> work, std::function<void(R)> done) {
    if (busy()) return false;
    auto result = std::make_shared<std::optional<R>>();
    auto progress = std::make_shared<TaskProgress>();
    launch(title, progress, [work = std::move(work), result, progress] { result->emplace(work(*progress)); },
           [done = std::move(done), result] {
             if (*result) done(std::move(**result));
           });
    return true;
  }

  // Waits for the running job, and for any job its `done` starts (tests, and closing the window).
  void wait();

 public slots:
  void cancel();

 signals:
  void started(const QString& title);
  // fraction in [0, 1]; secondsLeft < 0 while unknown.
  void progressed(double fraction, const QString& message, double secondsLeft);
  void finished();

 private:
  void launch(const QString& title, std::shared_ptr<TaskProgress> progress, std::function<void()> work,
              std::function<void()> done);
  void poll();

  QThread* m_thread = nullptr;
  std::shared_ptr<TaskProgress> m_progress;
  std::function<void()> m_done;
  QTimer m_poll;
  QElapsedTimer m_clock;
};

}  // namespace pcan::gui
