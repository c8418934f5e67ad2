// The Curvework workstation: a window around the document. Wiring only.
#include "app/gui/main_window.h"
#include "views/surface_view.h"

#include <QApplication>
#include <QSurfaceFormat>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  if ((!display || !*display) && (!wayland || !*wayland) && !platform) {
    std::fprintf(stderr,
                 "curvework: no display found (DISPLAY is not set), so the window cannot open.\n"
                 "  on a headless machine:  xvfb-run -a curvework [file]\n"
                 "  or use the batch CLI:   curvework-cli --help\n");
    return 2;
  }
  cw::views::SurfaceView::useVtkSurfaceFormat();

  QApplication app(argc, argv);
  QApplication::setOrganizationName("Curvework");
  QApplication::setApplicationName("Curvework");
  QApplication::setApplicationVersion(CURVEWORK_VERSION);

  cw::app::MainWindow window;
  window.restoreSession();  // where the designer left the window and its docks, if anywhere
  window.show();
  const QStringList args = QApplication::arguments().mid(1);
  QTimer::singleShot(0, &window, [&window, args] {
    window.startNewProject();
    window.offerRecovery();
    if (!args.isEmpty()) {
      QString error;
      if (!window.openPath(args.first(), &error))
        std::fprintf(stderr, "curvework: %s\n", error.toLocal8Bit().constData());
    }
  });
  return QApplication::exec();
}
