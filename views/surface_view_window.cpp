#include "views/surface_view_window.h"

#include <QCoreApplication>
#include <QEvent>
#include <QWidget>

namespace cw::views {

SurfaceViewWindow::SurfaceViewWindow(QWidget* eventTarget, Callbacks callbacks)
    : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate), target_(eventTarget), callbacks_(std::move(callbacks)) {
  // Keyboard focus stays with the view's widget, so the main window's shortcuts (undo, the
  // tools) keep working while the pointer is over the 3D view.
  setFlag(Qt::WindowDoesNotAcceptFocus);
}

bool SurfaceViewWindow::event(QEvent* e) {
  switch (e->type()) {
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonRelease:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseMove:
    case QEvent::Wheel:
    case QEvent::KeyPress:
    case QEvent::KeyRelease:
      // The window fills the view from its origin: the positions are the view's as they are.
      QCoreApplication::sendEvent(target_, e);
      return true;
    default: return QOpenGLWindow::event(e);
  }
}

}  // namespace cw::views
