#pragma once
// Internal to views/: the SurfaceView's private state, shared by its source files.
#include "views/surface_scene.h"
#include "views/surface_view.h"

#include <QLabel>
#include <QTimer>
#include <vtkCellPicker.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>

namespace cw::views {

struct SurfaceView::Internals {
  SurfaceScene scene;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkGenericRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  vtkNew<vtkCellPicker> curvePicker;
  std::shared_ptr<const core::LimitSurface> surface;
  NetworkDisplay network;  ///< as drawn: for picks near a curve, not only on it
  class SurfaceViewWindow* glWindow = nullptr;  ///< owned by its container, a child of the view
  QLabel* legend = nullptr;  ///< what the curve colours mean, over the view's corner
  PointerHandler handler;
  KeyHandler keyHandler;
  bool pointerCaptured = false;  ///< a press went to the handler: its moves and release follow
  bool hoverPicks = false;       ///< moves without a button get a surface pick too
  int handlerPicks = 0;
  bool glReady = false;
  double fullFrameMs = 0;          ///< the last frame drawn with the full surface
  double frameBudgetMs = 0;        ///< slower full frames use the coarse surface while things move
  bool standInReady = false;       ///< the stand-in has been drawn once (its GL buffers exist)
  double resolution = 1.0;         ///< the fraction of the view's pixels to draw (below 1 while things move)
  double appliedResolution = 1.0;  ///< the fraction VTK's window has now (set when the context is current)
  QTimer* idle = nullptr;          ///< back to the full surface when nothing moved for a while
  bool changed = false;            ///< something to draw has changed since the last frame was issued
  bool issueQueued = false;        ///< issueFrame is posted
  bool frameIssued = false;        ///< VTK has issued a frame that no paint has shown yet
};

}  // namespace cw::views
