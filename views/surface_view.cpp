#include "views/surface_view.h"

#include "views/surface_scene.h"
#include "views/surface_view_internals.h"
#include "views/surface_view_window.h"

#include "core/surface/limit_surface.h"

#include <Eigen/Geometry>

#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLFramebufferObject>
#include <QPainter>
#include <QVBoxLayout>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <QElapsedTimer>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>

namespace cw::views {


namespace {

// A press within this many pixels of a drawn curve picks it; the curve counts as hidden when
// the surface under it is nearer the eye by more than this many tube radii.
constexpr double kCurvePickPixels = 8.0;
// While the network moves (the live solver, a drag), a full frame slower than this (about 60
// frames a second) makes the view draw the surface one level coarser, until nothing has moved
// for kInteractiveIdleMs: on a GPU this never happens; with a software renderer it is the
// difference between a fluid drag and a stuttering one.
// The stand-in is also drawn at this fraction of the view's resolution (a quarter of the pixels
// to shade; the copy to the screen scales them up): in bench_gui_latency a coarse frame at full
// resolution took 19 to 27 ms in llvmpipe and the stand-in 14 to 16.
constexpr double kInteractiveFrameBudgetMs = 16.0;
constexpr double kInteractiveResolution = 0.5;
constexpr int kInteractiveIdleMs = 300;
constexpr double kCurvePickDepthRadii = 3.0;

/** The curve colours' legend: a small label in the view's top-left corner. A native window of
 *  its own, so it stays above the view's GL window; opaque, since nothing blends the two. */
QLabel* makeCurveLegend(QWidget* view) {
  auto swatch = [](CurveState state, const QString& name) {
    const auto c = curveStateColour(state);
    const QColor q = QColor::fromRgbF(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
    return QStringLiteral("<span style='color:%1'>&#9632;</span>&nbsp;%2").arg(q.name(), name);
  };
  auto* legend = new QLabel(view);
  legend->setObjectName("curveLegend");
  legend->setTextFormat(Qt::RichText);
  legend->setText(QStringList{swatch(CurveState::Idle, QObject::tr("curve")),
                              swatch(CurveState::Selected, QObject::tr("selected")),
                              swatch(CurveState::Active, QObject::tr("moving")),
                              swatch(CurveState::Locked, QObject::tr("locked")),
                              swatch(CurveState::Preview, QObject::tr("to be placed"))}
                      .join(QStringLiteral("&nbsp;&nbsp; ")));
  legend->setAttribute(Qt::WA_NativeWindow);
  legend->setStyleSheet(QStringLiteral("QLabel { background: rgb(236, 238, 241); "
                                       "padding: 2px 6px; color: #202020; }"));
  legend->setAttribute(Qt::WA_TransparentForMouseEvents);  // clicks go to the view under it
  legend->move(8, 8);
  legend->adjustSize();
  legend->hide();
  return legend;
}

// VTK asks its host window to make the context current and whether it is; Qt owns the context.
void onWindowEvent(vtkObject*, unsigned long eventId, void* clientData, void* callData) {
  auto* self = static_cast<SurfaceView*>(clientData);
  switch (eventId) {
    case vtkCommand::WindowMakeCurrentEvent: {
      // The context alone, not QOpenGLWindow::makeCurrent(), which may also rebind a
      // framebuffer behind VTK's cached GL state.
      QOpenGLContext* ctx = self->glContext();
      if (ctx && QOpenGLContext::currentContext() != ctx) ctx->makeCurrent(ctx->surface());
      break;
    }
    case vtkCommand::WindowIsCurrentEvent: {
      auto* current = QOpenGLContext::currentContext();
      *static_cast<bool*>(callData) = current != nullptr && current == self->glContext();
      break;
    }
    case vtkCommand::WindowFrameEvent: break;  // NoBlit: paintGL copies the frame itself
    default: break;
  }
}

void onInteractorRender(vtkObject*, unsigned long, void* clientData, void*) {
  auto* self = static_cast<SurfaceView*>(clientData);
  self->noteMotion();  // the camera turns, pans or zooms
  self->requestFrame();
}

}  // namespace

void SurfaceView::useVtkSurfaceFormat() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

SurfaceView::SurfaceView(QWidget* parent) : QWidget(parent), d_(std::make_unique<Internals>()) {
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);
  setMinimumSize(200, 150);
  d_->glWindow = new SurfaceViewWindow(this, {[this] { initializeGL(); }, [this] { paintGL(); },
                                              [this](int w, int h) { resizeGL(w, h); }});
  connect(d_->glWindow, &QOpenGLWindow::frameSwapped, this, [this] {
    emit frameShown();
    if (d_->changed) scheduleIssue();
  });
  auto* container = QWidget::createWindowContainer(d_->glWindow, this);
  container->setFocusPolicy(Qt::NoFocus);
  container->setAttribute(Qt::WA_TransparentForMouseEvents);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container);
  d_->legend = makeCurveLegend(this);
  d_->legend->raise();
  d_->frameBudgetMs = kInteractiveFrameBudgetMs;
  d_->idle = new QTimer(this);
  d_->idle->setSingleShot(true);
  d_->idle->setInterval(kInteractiveIdleMs);
  connect(d_->idle, &QTimer::timeout, this, [this] {
    if (!d_->scene.coarseSurfaceShown()) return;
    d_->scene.setCoarseSurface(false);
    d_->resolution = 1.0;
    requestFrame();
  });

  d_->window->SetOwnContext(false);
  d_->window->SetFrameBlitModeToNoBlit();
  d_->window->SwapBuffersOff();  // blitFrame copies from the render framebuffer itself
  d_->window->SetMultiSamples(0);
  d_->window->AddRenderer(d_->scene.renderer());
  vtkNew<vtkCallbackCommand> windowCb;
  windowCb->SetCallback(onWindowEvent);
  windowCb->SetClientData(this);
  d_->window->AddObserver(vtkCommand::WindowMakeCurrentEvent, windowCb);
  d_->window->AddObserver(vtkCommand::WindowIsCurrentEvent, windowCb);
  d_->window->AddObserver(vtkCommand::WindowFrameEvent, windowCb);

  d_->interactor->SetRenderWindow(d_->window);
  d_->interactor->SetInteractorStyle(d_->style);
  // The interactor must not render on its own: it asks Qt for a paint instead.
  d_->interactor->EnableRenderOff();
  vtkNew<vtkCallbackCommand> renderCb;
  renderCb->SetCallback(onInteractorRender);
  renderCb->SetClientData(this);
  d_->interactor->AddObserver(vtkCommand::RenderEvent, renderCb);
  d_->interactor->Initialize();

  d_->curvePicker->SetTolerance(0.004);  // tubes are thin: a few pixels of slack
  d_->curvePicker->PickFromListOn();
  d_->scene.resetCamera();
}

SurfaceView::~SurfaceView() {
  if (d_->glReady) {
    d_->glWindow->makeCurrent();
    d_->window->Finalize();
    d_->glWindow->doneCurrent();
  }
}

QOpenGLContext* SurfaceView::glContext() const { return d_->glWindow->context(); }

void SurfaceView::requestFrame() {
  // A frame is issued ahead of its paint (issueFrame), so that the renderer's threads draw it
  // while the event loop goes on; one at a time, the next after the swap that shows it.
  d_->changed = true;
  if (!d_->glReady) return d_->glWindow->update();
  if (!d_->frameIssued) scheduleIssue();
}

void SurfaceView::scheduleIssue() {
  if (d_->issueQueued) return;
  d_->issueQueued = true;
  QMetaObject::invokeMethod(this, &SurfaceView::issueFrame, Qt::QueuedConnection);
}

void SurfaceView::issueFrame() {
  d_->issueQueued = false;
  if (d_->frameIssued || !d_->changed) return;
  if (!d_->glReady || !d_->glWindow->isExposed()) return d_->glWindow->update();
  d_->glWindow->makeCurrent();
  renderScene();
  glContext()->functions()->glFlush();  // the renderer's threads start on it now
  d_->glWindow->doneCurrent();
  d_->frameIssued = true;
  d_->glWindow->update();
}

void SurfaceView::renderScene() {
  if (d_->resolution != d_->appliedResolution) applyRenderSize();
  d_->window->GetState()->ResetFramebufferBindings();  // Qt may have bound its own meanwhile
  QElapsedTimer frame;
  frame.start();
  d_->changed = false;
  d_->window->Render();
  emit frameSubmitted();
  if (!d_->scene.coarseSurfaceShown()) d_->fullFrameMs = static_cast<double>(frame.nsecsElapsed()) * 1e-6;
}

void SurfaceView::initializeGL() {
  d_->window->SetReadyForRendering(true);
  d_->window->SetMapped(1);
  d_->window->SetIsCurrent(true);
  d_->window->OpenGLInitContext();
  d_->glReady = true;
}

void SurfaceView::resizeGL(int, int) { applyRenderSize(); }

double SurfaceView::renderScale() const { return devicePixelRatioF() * d_->appliedResolution; }

void SurfaceView::applyRenderSize() {
  // Only here and in resizeGL (the context is current), so that every conversion between
  // widget and VTK pixels (renderScale) matches what VTK draws. A reduced resolution draws into
  // the lower-left part of VTK's framebuffer (a smaller viewport), which keeps its size, so
  // switching allocates nothing.
  d_->appliedResolution = d_->resolution;
  const double dpr = devicePixelRatioF(), r = d_->appliedResolution;
  const int pw = std::max(1, static_cast<int>(width() * dpr)), ph = std::max(1, static_cast<int>(height() * dpr));
  const int* size = d_->window->GetSize();
  if (size[0] != pw || size[1] != ph) d_->window->SetSize(pw, ph);
  d_->scene.renderer()->SetViewport(0, 0, r, r);
  // The interactor flips y and scales camera motion by its own size: the viewport's.
  const int vw = std::max(1, static_cast<int>(pw * r)), vh = std::max(1, static_cast<int>(ph * r));
  d_->interactor->SetSize(vw, vh);
  d_->interactor->SetEventSize(vw, vh);
}

void SurfaceView::paintGL() {
  if (!d_->glReady) return;
  // An expose or a resize paints what is there now; a frame issued ahead is shown as it is.
  if (!d_->frameIssued || d_->resolution != d_->appliedResolution) renderScene();
  d_->frameIssued = false;
  d_->window->GetState()->ResetFramebufferBindings();
  blitFrame(d_->glWindow->defaultFramebufferObject(), QSize(width(), height()) * devicePixelRatioF());
  emit frameDrawn();
  // Slow full frames mean the stand-in will be drawn once things move: prepare it now, while
  // nothing does, so the first frame of a drag does not also build its GL buffers.
  if (!d_->standInReady && d_->fullFrameMs > d_->frameBudgetMs && !d_->scene.coarseSurfaceShown())
    QTimer::singleShot(0, this, &SurfaceView::prepareStandIn);
}

void SurfaceView::blitFrame(unsigned int framebuffer, const QSize& pixels) {
  // Copy (and scale) what VTK drew into `framebuffer`, then force alpha to 1 so a compositor
  // does not blend the view with what lies behind it (Mesa keeps VTK's alpha).
  auto* f = glContext()->extraFunctions();
  vtkOpenGLState* state = d_->window->GetState();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  const GLenum drawBuffer = framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0;
  f->glDrawBuffers(1, &drawBuffer);
  const bool scissor = f->glIsEnabled(GL_SCISSOR_TEST);
  if (scissor) {
    state->vtkglDisable(GL_SCISSOR_TEST);
    f->glDisable(GL_SCISSOR_TEST);
  }
  // Straight from VTK's render framebuffer (SwapBuffers is off: VTK does not copy it into its
  // display framebuffer first), and only the viewport drawn.
  vtkOpenGLFramebufferObject* rendered = d_->window->GetRenderFramebuffer();
  rendered->Bind(GL_READ_FRAMEBUFFER);
  rendered->ActivateReadBuffer(0);
  const int* size = d_->window->GetSize();
  const int sw = std::max(1, static_cast<int>(size[0] * d_->appliedResolution));
  const int sh = std::max(1, static_cast<int>(size[1] * d_->appliedResolution));
  f->glBlitFramebuffer(0, 0, sw, sh, 0, 0, pixels.width(), pixels.height(), GL_COLOR_BUFFER_BIT,
                       sw == pixels.width() && sh == pixels.height() ? GL_NEAREST : GL_LINEAR);
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0, 0, 0, 1);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  if (scissor) {
    state->vtkglEnable(GL_SCISSOR_TEST);
    f->glEnable(GL_SCISSOR_TEST);
  }
  // VTK caches its framebuffer bindings; ours went behind its back.
  state->ResetFramebufferBindings();
}

void SurfaceView::prepareStandIn() {
  if (d_->standInReady || !d_->glReady || !d_->glWindow->isExposed() || d_->scene.coarseSurfaceShown()) return;
  d_->standInReady = true;
  // One frame of the stand-in, never shown (it goes to the back buffer, which the next frame
  // draws over before any swap): it builds the coarse surface's GL buffers and makes the
  // software renderer compile its scaled copy, some 25 ms of the first frame of a drag.
  d_->glWindow->makeCurrent();
  d_->scene.setCoarseSurface(true);
  d_->resolution = kInteractiveResolution;
  applyRenderSize();
  d_->window->GetState()->ResetFramebufferBindings();
  d_->window->Render();
  blitFrame(d_->glWindow->defaultFramebufferObject(), QSize(width(), height()) * devicePixelRatioF());
  d_->scene.setCoarseSurface(false);
  d_->resolution = 1.0;
  applyRenderSize();
  d_->glWindow->doneCurrent();
  d_->frameIssued = false;  // that frame was drawn over: the paint draws the scene again
}

QImage grabWidget(QWidget& widget) {
  QImage image = widget.grab().toImage();
  QPainter painter(&image);
  QList<SurfaceView*> views = widget.findChildren<SurfaceView*>();
  if (auto* self = qobject_cast<SurfaceView*>(&widget)) views.prepend(self);
  for (SurfaceView* v : views) {
    if (!v->isVisible()) continue;
    const QImage frame = v->grabView();
    if (frame.isNull()) continue;
    const QPoint at = v->mapTo(&widget, QPoint(0, 0));
    painter.drawImage(QRect(at, v->size()), frame);
    v->render(&painter, at, QRegion(), QWidget::DrawChildren);  // the legend over the frame
  }
  return image;
}

QImage SurfaceView::grabView() {
  if (!d_->glReady || !d_->glWindow->isExposed()) return {};
  // What the view shows when still: the full surface at full resolution.
  d_->idle->stop();
  d_->scene.setCoarseSurface(false);
  d_->resolution = 1.0;
  d_->glWindow->makeCurrent();
  applyRenderSize();
  const QSize pixels = QSize(width(), height()) * devicePixelRatioF();
  QOpenGLFramebufferObject target(pixels);
  // Making the target rebinds framebuffers behind VTK's cache: VTK would read Qt's instead.
  d_->window->GetState()->ResetFramebufferBindings();
  d_->window->Render();
  blitFrame(target.handle(), pixels);
  QImage image = target.toImage().convertToFormat(QImage::Format_RGB32);
  d_->window->GetState()->ResetFramebufferBindings();
  image.setDevicePixelRatio(devicePixelRatioF());
  d_->glWindow->doneCurrent();
  d_->frameIssued = false;  // drawn over, as in prepareStandIn
  requestFrame();
  return image;
}

std::shared_ptr<const SurfaceDrawing> SurfaceView::prepareSurface(const core::LimitSurface& surface, int level) {
  return SurfaceScene::prepareSurface(surface, level);
}

bool SurfaceView::shows(const core::LimitSurface* surface, int level) const { return d_->scene.shows(surface, level); }

void SurfaceView::setSurface(std::shared_ptr<const core::LimitSurface> surface, int subdivisionLevel,
                             std::shared_ptr<const SurfaceDrawing> prepared) {
  const bool first = !d_->scene.hasSurface();
  d_->surface = std::move(surface);
  d_->scene.setSurface(d_->surface.get(), subdivisionLevel, std::move(prepared));
  d_->standInReady = false;  // maybe another stand-in
  if (first) d_->scene.resetCamera();
  requestFrame();
}

void SurfaceView::setInteractiveFrameBudget(double ms) { d_->frameBudgetMs = ms; }

std::vector<int> SurfaceView::drawnLevels(int level) {
  if (coarseLevelFor(level) == level) return {level};
  return {level, coarseLevelFor(level)};
}

bool SurfaceView::drawingCoarseSurface() const { return d_->scene.coarseSurfaceShown(); }

double SurfaceView::drawnResolution() const { return d_->appliedResolution; }

double SurfaceView::lastFullFrameMs() const { return d_->fullFrameMs; }

void SurfaceView::noteMotion() {
  if (d_->fullFrameMs > d_->frameBudgetMs && !d_->scene.coarseSurfaceShown()) {
    d_->scene.setCoarseSurface(true);
    d_->resolution = kInteractiveResolution;
  }
  d_->idle->start();
}

const NetworkDisplay& SurfaceView::network() const { return d_->network; }

void SurfaceView::setNetwork(const NetworkDisplay& network) {
  noteMotion();
  d_->network = network;
  d_->legend->setVisible(!network.curves.empty());
  d_->scene.setNetwork(network);
  d_->curvePicker->InitializePickList();
  for (const auto& a : d_->scene.curveActors()) d_->curvePicker->AddPickList(a);
  requestFrame();
}

NetworkUpdate SurfaceView::lastNetworkUpdate() const { return d_->scene.lastNetworkUpdate(); }

int SurfaceView::pickCurve(const QPoint& widgetPos, Eigen::Vector3d* position) const {
  if (d_->scene.curveActors().empty()) return -1;
  const double dpr = renderScale();
  if (d_->curvePicker->Pick(widgetPos.x() * dpr, (height() - widgetPos.y() - 1) * dpr, 0, d_->scene.renderer())) {
    const int curve = d_->scene.curveOfActor(d_->curvePicker->GetActor());
    double p[3];
    d_->curvePicker->GetPickPosition(p);
    const Eigen::Vector3d at(p[0], p[1], p[2]);
    // The curve picker sees only the tubes: one behind the surface is not under the pointer.
    if (curve >= 0 && !hiddenBySurface(at)) {
      if (position) *position = at;
      return curve;
    }
  }
  return curveNear(widgetPos, position);
}

QPointF SurfaceView::projectF(const Eigen::Vector3d& world) const {
  vtkRenderer* r = d_->scene.renderer();
  r->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  r->WorldToDisplay();
  const double* dp = r->GetDisplayPoint();
  const double dpr = renderScale();
  return {dp[0] / dpr, height() - 1 - dp[1] / dpr};
}

int SurfaceView::curveNear(const QPoint& widgetPos, Eigen::Vector3d* position) const {
  // A tube a few pixels wide is hard to hit: the nearest drawn curve within a few pixels of
  // the pointer counts, unless the surface hides it there.
  struct Candidate { double d2; int curve; Eigen::Vector3d at; };
  std::vector<Candidate> near;
  const QPointF q(widgetPos);
  const double tolerance2 = kCurvePickPixels * kCurvePickPixels;
  for (std::size_t c = 0; c < d_->network.curves.size(); ++c) {
    const NetworkDisplay::Curve& curve = d_->network.curves[c];
    if (curve.state == CurveState::Preview || curve.points.size() < 2) continue;
    const std::size_t n = curve.points.size(), segments = curve.closed ? n : n - 1;
    Candidate best{tolerance2, -1, {}};
    for (std::size_t i = 0; i < segments; ++i) {
      const Eigen::Vector3d& pa = curve.points[i];
      const Eigen::Vector3d& pb = curve.points[(i + 1) % n];
      const QPointF a = projectF(pa), ab = projectF(pb) - a;
      const double len2 = QPointF::dotProduct(ab, ab);
      const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(q - a, ab) / len2, 0.0, 1.0) : 0.0;
      const QPointF off = a + t * ab - q;
      const double d2 = QPointF::dotProduct(off, off);
      if (d2 < best.d2) best = {d2, static_cast<int>(c), pa + t * (pb - pa)};
    }
    if (best.curve >= 0) near.push_back(best);
  }
  std::sort(near.begin(), near.end(), [](const Candidate& a, const Candidate& b) { return a.d2 < b.d2; });
  for (const Candidate& k : near) {
    if (hiddenBySurface(k.at)) continue;
    if (position) *position = k.at;
    return k.curve;
  }
  return -1;
}

bool SurfaceView::hiddenBySurface(const Eigen::Vector3d& point) const {
  double eye[3];
  d_->scene.renderer()->GetActiveCamera()->GetPosition(eye);
  const Eigen::Vector3d e(eye[0], eye[1], eye[2]);
  Eigen::Vector3d hit;
  return pickSurface(projectF(point).toPoint(), &hit) &&
         (hit - e).norm() < (point - e).norm() - kCurvePickDepthRadii * d_->network.radius;
}

QPoint SurfaceView::project(const Eigen::Vector3d& world) const {
  vtkRenderer* r = d_->scene.renderer();
  r->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  r->WorldToDisplay();
  double* dp = r->GetDisplayPoint();
  const double dpr = renderScale();
  return QPoint(static_cast<int>(std::lround(dp[0] / dpr)), static_cast<int>(std::lround(height() - 1 - dp[1] / dpr)));
}

void SurfaceView::setControlMeshVisible(bool visible) {
  d_->scene.setControlMeshVisible(visible);
  requestFrame();
}

bool SurfaceView::controlMeshVisible() const { return d_->scene.controlMeshVisible(); }

void SurfaceView::setPointerHandler(PointerHandler handler) { d_->handler = std::move(handler); }

void SurfaceView::setHoverPicks(bool on) { d_->hoverPicks = on; }

int SurfaceView::handlerPickCount() const { return d_->handlerPicks; }

void SurfaceView::setKeyHandler(KeyHandler handler) { d_->keyHandler = std::move(handler); }

bool SurfaceView::pickSurface(const QPoint& widgetPos, Eigen::Vector3d* position) const {
  if (!d_->scene.hasSurface() || !d_->surface) return false;
  // The ray through the pixel, from the near to the far clipping plane, cast on the limit
  // surface itself (its search tree and Newton): a VTK cell pick tests every triangle of the
  // drawn surface, some 10 ms per mouse move on the bunny, and finds a point of a flat facet.
  const double dpr = renderScale();
  const double x = widgetPos.x() * dpr;
  const double y = (height() - widgetPos.y() - 1) * dpr;  // VTK's origin is bottom-left
  vtkRenderer* r = d_->scene.renderer();
  Eigen::Vector3d ends[2];
  for (int k = 0; k < 2; ++k) {
    r->SetDisplayPoint(x, y, k);
    r->DisplayToWorld();
    const double* w = r->GetWorldPoint();
    if (w[3] == 0) return false;
    ends[k] = Eigen::Vector3d(w[0], w[1], w[2]) / w[3];
  }
  const auto hit = d_->surface->pick(ends[0], ends[1] - ends[0]);
  if (!hit) return false;
  if (position) *position = hit->position;
  return true;
}

bool SurfaceView::offerToHandler(PointerEvent::Kind kind, QMouseEvent* e) {
  if (!d_->handler) return false;
  PointerEvent ev;
  ev.kind = kind;
  ev.button = e->button();
  ev.buttons = e->buttons();
  ev.modifiers = e->modifiers();
  ev.widgetPos = e->position().toPoint();
  const bool hovering = kind == PointerEvent::Kind::Move && e->buttons() == Qt::NoButton;
  if (!hovering || d_->hoverPicks) {
    ev.hit = pickSurface(ev.widgetPos, &ev.position);
    ++d_->handlerPicks;
  }
  // Only a press starts anything on a curve; moves and releases need the surface point alone.
  if (kind == PointerEvent::Kind::Press) ev.curve = pickCurve(ev.widgetPos, &ev.curvePosition);
  fillRay(ev);
  const bool consumed = d_->handler(ev);
  if (kind == PointerEvent::Kind::Press) d_->pointerCaptured = consumed;
  if (kind == PointerEvent::Kind::Release) {
    const bool wasCaptured = d_->pointerCaptured;
    d_->pointerCaptured = false;
    return consumed || wasCaptured;
  }
  return consumed || d_->pointerCaptured;
}

namespace {
void setEventInfo(vtkRenderWindowInteractor* iren, double dpr, const QPointF& pos, Qt::KeyboardModifiers mods,
                  int repeat = 0) {
  iren->SetEventInformationFlipY(static_cast<int>(pos.x() * dpr), static_cast<int>(pos.y() * dpr),
                                 (mods & Qt::ControlModifier) ? 1 : 0, (mods & Qt::ShiftModifier) ? 1 : 0, 0,
                                 repeat);
  iren->SetAltKey((mods & Qt::AltModifier) ? 1 : 0);
}
}  // namespace

void SurfaceView::mousePressEvent(QMouseEvent* e) {
  setFocus();
  if (offerToHandler(PointerEvent::Kind::Press, e)) return;
  setEventInfo(d_->interactor, renderScale(), e->position(), e->modifiers(), e->type() == QEvent::MouseButtonDblClick);
  switch (e->button()) {
    case Qt::LeftButton: d_->interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent); break;
    case Qt::MiddleButton: d_->interactor->InvokeEvent(vtkCommand::MiddleButtonPressEvent); break;
    case Qt::RightButton: d_->interactor->InvokeEvent(vtkCommand::RightButtonPressEvent); break;
    default: break;
  }
}

void SurfaceView::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() != Qt::NoButton) noteMotion();  // a drag: keep the stand-in until it ends
  if (offerToHandler(PointerEvent::Kind::Move, e)) return;
  setEventInfo(d_->interactor, renderScale(), e->position(), e->modifiers());
  d_->interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
  if (e->buttons() != Qt::NoButton) emit cameraChanged();
}

void SurfaceView::mouseReleaseEvent(QMouseEvent* e) {
  if (offerToHandler(PointerEvent::Kind::Release, e)) return;
  setEventInfo(d_->interactor, renderScale(), e->position(), e->modifiers());
  switch (e->button()) {
    case Qt::LeftButton: d_->interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent); break;
    case Qt::MiddleButton: d_->interactor->InvokeEvent(vtkCommand::MiddleButtonReleaseEvent); break;
    case Qt::RightButton: d_->interactor->InvokeEvent(vtkCommand::RightButtonReleaseEvent); break;
    default: break;
  }
}

void SurfaceView::wheelEvent(QWheelEvent* e) {
  setEventInfo(d_->interactor, renderScale(), e->position(), e->modifiers());
  const int dy = e->angleDelta().y();
  if (dy > 0) d_->interactor->InvokeEvent(vtkCommand::MouseWheelForwardEvent);
  if (dy < 0) d_->interactor->InvokeEvent(vtkCommand::MouseWheelBackwardEvent);
  emit cameraChanged();
}

void SurfaceView::keyPressEvent(QKeyEvent* e) {
  if (d_->keyHandler && d_->keyHandler(e->key(), e->modifiers())) return;
  const QByteArray text = e->text().toLatin1();
  const char ascii = text.isEmpty() ? 0 : text[0];
  d_->interactor->SetKeyEventInformation((e->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                         (e->modifiers() & Qt::ShiftModifier) ? 1 : 0, ascii,
                                         e->isAutoRepeat() ? 1 : 0, text.constData());
  d_->interactor->InvokeEvent(vtkCommand::KeyPressEvent);
  // VTK's default char handling includes 'q'/'e' (exit) and 'w'/'s' (render style): keep only
  // the camera keys a designer expects.
  if (ascii == 'r' || ascii == 'f') d_->interactor->InvokeEvent(vtkCommand::CharEvent);
  QWidget::keyPressEvent(e);
}

void SurfaceView::keyReleaseEvent(QKeyEvent* e) {
  d_->interactor->InvokeEvent(vtkCommand::KeyReleaseEvent);
  QWidget::keyReleaseEvent(e);
}

}  // namespace cw::views
