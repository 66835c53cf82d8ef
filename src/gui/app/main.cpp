// pointcloudannotator [FILES...]: the window, opening what it is given (a PLY, PTX files, a
// packet's PCF or GLF) or nothing.

#include <QApplication>
#include <QCommandLineParser>
#include <QRegularExpression>

#include "gui/app/application.h"
#include "gui/app/main_window.h"

int main(int argc, char** argv) {
  pcan::gui::prepareApplication();
  QApplication app(argc, argv);
  pcan::gui::nameApplication();
  QCommandLineParser parser;
  parser.setApplicationDescription("Geometric and semantic annotation of 3D point clouds.");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("files", "A PLY, one or more PTX files (one scan each), or a packet's PCF or GLF.",
                               "[FILES...]");
  QCommandLineOption glf("glf", "An annotation (GLF; its SLF beside it) to load onto the scan.", "GLF");
  parser.addOption(glf);
  QCommandLineOption screenshot("screenshot", "Once the files are open and drawn, save the window as PNG and quit (docs/screenshots).", "PNG");
  parser.addOption(screenshot);
  parser.process(app);
  pcan::gui::MainWindow window;
  window.show();
  QString slf = parser.value(glf);
  slf.replace(QRegularExpression("\\.glf$"), ".slf");
  if (parser.isSet(screenshot)) pcan::gui::screenshotWhenDrawn(window, parser.value(screenshot));
  if (!parser.positionalArguments().isEmpty()) {
    window.openFiles(parser.positionalArguments(), parser.value(glf), parser.isSet(glf) ? slf : QString());
  }
  return app.exec();
}
