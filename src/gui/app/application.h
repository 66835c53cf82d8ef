#pragma once
// What every process showing the window sets up, the application's and the GUI tests' alike.

class QString;

namespace pcan::gui {

class MainWindow;

// Before the QApplication exists: OpenGL 3.3 core for every view (the 3D view's shaders).
void prepareApplication();
// After: the names QSettings files its state under.
void nameApplication();
// Once a document is open and every point drawn, saves the window at `png` and quits (exit 1
// when the open failed or the picture could not be written).
void screenshotWhenDrawn(MainWindow& window, const QString& png);

}  // namespace pcan::gui
