#include "gui/app/application.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QScreen>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>

#include "gui/app/main_window.h"
#include "gui/viewer3d/point_view.h"

namespace pcan::gui {

void prepareApplication() {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setSwapInterval(0);  // frame times are measured; do not wait for a vertical blank
  QSurfaceFormat::setDefaultFormat(format);
}

void nameApplication() {
  QApplication::setOrganizationName("PointCloudAnnotator");
  QApplication::setApplicationName("PointCloudAnnotator");
  QApplication::setApplicationVersion("0.1.0");
}

void screenshotWhenDrawn(MainWindow& window, const QString& png) {
  QObject::connect(&window.tasks(), &TaskRunner::finished, &window, [&window, png] {
    // After the open's result is applied (queued behind this signal) and the first view is framed
    // for the window's final shape (the view does so 100 ms after its last resize), draw
    // everything, then grab.
    QTimer::singleShot(300, &window, [&window, png] {
      if (!window.session().document()) {
        std::fprintf(stderr, "pointcloudannotator: nothing opened, no screenshot\n");
        QApplication::exit(1);
        return;
      }
      QApplication::processEvents();  // the layout of the panoramas' tabs, the first frames
      PointView& view = window.pointView();
      view.drawEverythingNextFrame();
      bool drawn = false;
      const auto c = QObject::connect(&view, &PointView::frameDrawn, [&drawn](double, std::size_t, bool) { drawn = true; });
      view.update();
      QElapsedTimer waited;
      waited.start();
      while (!drawn && waited.elapsed() < 10000) QApplication::processEvents(QEventLoop::AllEvents, 10);
      QObject::disconnect(c);
      QApplication::processEvents();
      // What the screen shows (the X server's picture of the window), overlays included.
      QPixmap picture = window.screen()->grabWindow(window.winId());
      if (picture.isNull()) picture = window.grab();
      const bool ok = picture.save(png);
      if (!ok) std::fprintf(stderr, "pointcloudannotator: %s: cannot write the screenshot\n", qPrintable(png));
      QApplication::exit(ok ? 0 : 1);
    });
  });
}

}  // namespace pcan::gui
