#pragma once
// Internal to views/: the native GL window a SurfaceView draws into.
#include <QOpenGLWindow>
#include <functional>

class QWidget;

namespace cw::views {

/** A QOpenGLWindow embedded in the SurfaceView (QWidget::createWindowContainer) that hands its
 *  GL callbacks to the view and forwards pointer and key events to it. A native window, not a
 *  QOpenGLWidget: a QOpenGLWidget's every frame makes Qt compose the whole main window in GL
 *  (the widgets' backing store and the view's texture, then a swap of the whole window), which
 *  with a software renderer cost more than drawing the scene (bench_gui_latency: 45 ms per
 *  update of a 1600x1000 window against 15 ms of VTK rendering). A native window swaps only
 *  its own pixels. */
class SurfaceViewWindow : public QOpenGLWindow {
public:
  struct Callbacks {
    std::function<void()> initialize, paint;
    std::function<void(int, int)> resize;
  };
  SurfaceViewWindow(QWidget* eventTarget, Callbacks callbacks);

protected:
  void initializeGL() override { callbacks_.initialize(); }
  void resizeGL(int w, int h) override { callbacks_.resize(w, h); }
  void paintGL() override { callbacks_.paint(); }
  bool event(QEvent* e) override;

private:
  QWidget* target_;
  Callbacks callbacks_;
};

}  // namespace cw::views
