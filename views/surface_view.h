#pragma once
#include "core/project/project_settings.h"
#include "core/mesh/control_mesh.h"
#include "views/network_display.h"
#include "views/scored_segment.h"

#include <Eigen/Core>
#include <QWidget>

class QOpenGLContext;
#include <functional>
#include <memory>

namespace cw::core { class LimitSurface; }
namespace cw::views { class SolidPreview; struct SurfaceDrawing; struct SketchDisplay; }

namespace cw::views {

/** A pointer event on the 3D view, with what lies under the cursor. */
struct PointerEvent {
  enum class Kind { Press, Move, Release };
  Kind kind = Kind::Press;
  Qt::MouseButton button = Qt::NoButton;
  Qt::MouseButtons buttons;
  Qt::KeyboardModifiers modifiers;
  QPoint widgetPos;
  bool hit = false;             ///< the cursor is over the surface
  Eigen::Vector3d position{0, 0, 0};  ///< picked world point when hit
  Eigen::Vector3d viewDirection{0, 0, -1};  ///< from the eye into the scene
  Eigen::Vector3d rayOrigin{0, 0, 0};       ///< the pointer's ray into the scene (near plane)
  Eigen::Vector3d rayDirection{0, 0, -1};   ///< unit
  int curve = -1;               ///< the network curve under (or near) the cursor, on a press
  Eigen::Vector3d curvePosition{0, 0, 0};  ///< picked point on that curve's tube
};

/** The central 3D view. A widget holding a native GL window (SurfaceViewWindow) that drives a
 *  VTK render window in Qt 6's own GL context (Debian's VTK Qt module is built against Qt 5 and
 *  cannot be used). Mouse and keys go
 *  to a VTK interactor with a trackball camera, unless the pointer handler (the active layout
 *  mode) takes the event first. VTK stays behind the pimpl. */
class SurfaceView : public QWidget {
  Q_OBJECT
public:
  explicit SurfaceView(QWidget* parent = nullptr);
  ~SurfaceView() override;

  /** Sets the application's default GL surface format to what VTK needs (desktop OpenGL 3.2+
   *  core, depth buffer, no multisampling). Call before constructing the QApplication. */
  static void useVtkSurfaceFormat();

  /** Shows a limit surface (null: none). The view keeps it alive for picking. `prepared`
   *  (prepareSurface of this surface and level, made on a worker) leaves the GUI thread only
   *  the swap; nothing is rebuilt when the surface is shown at that level already. */
  void setSurface(std::shared_ptr<const core::LimitSurface> surface, int subdivisionLevel,
                  std::shared_ptr<const SurfaceDrawing> prepared = {});
  /** What setSurface draws, made on any thread (it builds missing tessellations). */
  static std::shared_ptr<const SurfaceDrawing> prepareSurface(const core::LimitSurface& surface, int subdivisionLevel);
  /** Whether this surface is shown at this level. */
  bool shows(const core::LimitSurface* surface, int subdivisionLevel) const;
  /** Draws the curve network on the surface (replaces the previous one). */
  void setNetwork(const NetworkDisplay& network);
  /** What the last setNetwork did to the curve tubes (for tests and benchmarks). */
  NetworkUpdate lastNetworkUpdate() const;
  /** The network as last drawn. */
  const NetworkDisplay& network() const;
  /** While the network moves, full frames slower than `ms` make the view draw the surface one
   *  tessellation level coarser until it has been still for a moment (default 16 ms). */
  void setInteractiveFrameBudget(double ms);
  /** The tessellation levels setSurface(surface, level) draws: building them beforehand
   *  (LimitSurface::sharedTessellation, on a worker) leaves the GUI thread only the drawing. */
  static std::vector<int> drawnLevels(int level);
  /** Something in view moves (the network, the camera): while full frames are over budget,
   *  draws the coarse surface at a reduced resolution until nothing has moved for a moment. */
  void noteMotion();
  bool drawingCoarseSurface() const;
  /** The fraction of the view's pixels drawn: below 1 while the coarse surface stands in. */
  double drawnResolution() const;
  double lastFullFrameMs() const;  ///< how long the last frame with the full surface took
  void setControlMeshVisible(bool visible);
  bool controlMeshVisible() const;
  void resetCamera();
  /** Turns the camera about the view-up axis; used by tests and the view menu. */
  void rotateCamera(double azimuthDegrees, double elevationDegrees);

  /** Draws scored segments (the analysis heatmap) coloured over [lo, hi] with a scalar bar;
   *  empty removes them. The surface and network stay as they are. */
  void setVirtualEdges(const std::vector<ScoredSegment>& edges, double lo, double hi);
  bool virtualEdgesVisible() const;
  /** The heatmap scalar bar's title (names the highest score when it is above the range). */
  QString scalarBarTitle() const;
  /** Colours the surface by a field given per control vertex (the packing's sizing field),
   *  from `lo` to `hi`, with a scalar bar titled `title`; empty restores the plain surface. */
  void setSurfaceField(const std::vector<double>& perControlVertex, double lo, double hi, const QString& title);
  bool surfaceFieldVisible() const;
  /** Draws polylines as the network's mode shape (empty removes them). */
  void setModeShape(const std::vector<std::vector<Eigen::Vector3d>>& polylines);
  bool modeShapeVisible() const;
  /** Draws slice curves before (white) and after (crimson) their analogy; both empty remove them. */
  void setSliceCurves(const std::vector<std::vector<Eigen::Vector3d>>& before,
                      const std::vector<std::vector<Eigen::Vector3d>>& after);
  int sliceCurvesShown() const;
  /** Draws the sketch (replaces the previous one). */
  void setSketch(const SketchDisplay& sketch);
  int sketchCurvesShown() const;
  /** The length in model units of one widget pixel at a world point's depth (to turn a pixel
   *  threshold into a distance). */
  double pixelSize(const Eigen::Vector3d& world) const;
  /** Where a world point appears in the widget, unrounded. */
  QPointF projectPoint(const Eigen::Vector3d& world) const { return projectF(world); }

  /** The printable solid to preview (null: none), shown instead of the network's tubes while
   *  setSolidShown(true); red markers at places the designer should look at. */
  void setSolid(std::shared_ptr<const SolidPreview> solid);
  void setSolidShown(bool shown);
  bool solidShown() const;
  void setPrintMarkers(const std::vector<Eigen::Vector3d>& at, double radius);
  /** Turns the camera to look at `point` (with a surface: at the surface point nearest to it,
   *  from outside along the normal), framing a few times `radius` and at least a part of the
   *  shape, so the spot is in view and the designer sees where it is. */
  void focusOn(const Eigen::Vector3d& point, double radius);
  /** The camera's focal point, for tests. */
  Eigen::Vector3d focalPoint() const;
  /** The camera as position, focal point and view-up (to link two views); setCamera does not
   *  emit cameraChanged, so linked views do not echo. */
  struct CameraPose {
    Eigen::Vector3d position, focalPoint, viewUp;
    double viewAngle = 30.0;  ///< vertical, degrees
  };
  CameraPose camera() const;
  void setCamera(const CameraPose& pose);
  /** The camera as a project keeps it (core::ProjectSettings), and back. */
  core::CameraView cameraView() const;
  void setCameraView(const core::CameraView& view);

  /** Renders now, in full detail, and returns the frame as an image (what the user sees). */
  QImage grabView();
  /** Schedules a frame (the view draws in a native window: QWidget::update does not reach it). */
  void requestFrame();
  /** The GL context VTK draws with (null until the view is first exposed). */
  QOpenGLContext* glContext() const;

  /** Returns true when the handler consumed the event (the camera then ignores it). */
  using PointerHandler = std::function<bool(const PointerEvent&)>;
  void setPointerHandler(PointerHandler handler);
  /** Keys go to this handler first (the active mode); true means consumed. */
  using KeyHandler = std::function<bool(int key, Qt::KeyboardModifiers modifiers)>;
  void setKeyHandler(KeyHandler handler);

  /** Whether moves with no button held reach the handler with a surface pick (a mode that
   *  shows something under the pointer asks for it). Off by default: a pick casts a ray
   *  against the whole surface, and no mode reads hovering moves yet. */
  void setHoverPicks(bool on);
  /** Surface picks made for the pointer handler so far; for tests. */
  int handlerPickCount() const;

  /** Picks the surface under a widget position. */
  bool pickSurface(const QPoint& widgetPos, Eigen::Vector3d* position) const;
  /** Picks a network curve's tube under a widget position, or the nearest curve drawn within a
   *  few pixels of it and not hidden by the surface: its index, or -1. */
  int pickCurve(const QPoint& widgetPos, Eigen::Vector3d* position) const;
  /** Where a world point appears in the widget (for tests that click on things). */
  QPoint project(const Eigen::Vector3d& world) const;

signals:
  void cameraChanged();
  /** A frame was drawn (for benchmarks: how many of the network's changes reach the screen). */
  void frameDrawn();
  /** VTK has issued a frame (the renderer's threads draw it now), and the frame is on screen
   *  (after the swap, when a software renderer's threads are done with it): the live solver
   *  leaves them the cores in between. */
  void frameSubmitted();
  void frameShown();

protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void keyReleaseEvent(QKeyEvent* e) override;

private:
  void initializeGL();
  void resizeGL(int w, int h);
  void paintGL();
  void issueFrame();
  void scheduleIssue();
  void renderScene();
  void blitFrame(unsigned int framebuffer, const QSize& pixels);
  double renderScale() const;  // VTK pixels per widget pixel
  void applyRenderSize();
  void prepareStandIn();
  QPointF projectF(const Eigen::Vector3d& world) const;
  int curveNear(const QPoint& widgetPos, Eigen::Vector3d* position) const;
  bool hiddenBySurface(const Eigen::Vector3d& point) const;
  bool offerToHandler(PointerEvent::Kind kind, QMouseEvent* e);
  void fillRay(PointerEvent& ev) const;
  struct Internals;
  std::unique_ptr<Internals> d_;
};

/** QWidget::grab with the frame of every SurfaceView in `widget` drawn in: their native GL
 *  windows are not part of a widget's own rendering. For screenshots of whole windows. */
QImage grabWidget(QWidget& widget);

}  // namespace cw::views
