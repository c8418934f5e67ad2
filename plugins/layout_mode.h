#pragma once
#include "core/surface/surface_point.h"

#include <Eigen/Core>
#include <QPoint>
#include <QPointF>
#include <QString>
#include <Qt>
#include <functional>
#include <optional>
#include <vector>

class QWidget;

namespace cw::commands { class Document; class LiveSolver; }

namespace cw::plugins {

/** What a mode hears about the pointer on the 3D view. Kept free of widget types so modes do
 *  not depend on one view class. */
struct ViewEvent {
  bool hit = false;                        ///< the pointer is over the surface
  Eigen::Vector3d position{0, 0, 0};       ///< picked world point when hit
  std::optional<core::SurfacePoint> surfacePoint;  ///< the limit-surface point under the pointer
  int curve = -1;                          ///< the network curve under the pointer, or -1
  Eigen::Vector3d curvePosition{0, 0, 0};  ///< picked point on that curve
  Eigen::Vector3d viewDirection{0, 0, -1}; ///< from the eye into the scene, for orienting on screen
  Eigen::Vector3d rayOrigin{0, 0, 0};      ///< the pointer's ray into the scene, for drawing on planes
  Eigen::Vector3d rayDirection{0, 0, -1};  ///< unit
  QPoint screenPos;                        ///< pointer position in the view, pixels
  Qt::MouseButton button = Qt::NoButton;
  Qt::MouseButtons buttons;
  Qt::KeyboardModifiers modifiers;
};

/** What a mode wants the 3D view to emphasise on the network. */
struct NetworkHighlight {
  std::optional<int> selected;
  std::vector<int> active;                 ///< curves the solver moves
  std::optional<Eigen::Vector3d> marker;   ///< a pending pick
  std::vector<Eigen::Vector3d> preview;    ///< a curve about to be placed (drawn, not pickable)
  bool previewClosed = false;
};

/** A plane the view shows while sketching (the construction plane, the plane of symmetry). */
struct PlaneHighlight {
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};
  double size = 1;
};

/** What the Sketch mode wants drawn with the document's sketch. */
struct SketchHighlight {
  std::vector<int> selected;
  std::vector<Eigen::Vector3d> stroke;   ///< being drawn
  std::vector<Eigen::Vector3d> pending;  ///< a symmetric stroke waiting for its partner
  std::vector<Eigen::Vector3d> loop;     ///< the loop the Fill tool found, before it is filled
  std::vector<Eigen::Vector3d> markers;  ///< picked places (the dragger's interval ends)
  std::optional<PlaneHighlight> plane, symmetry;
  bool showPatches = false;  ///< draw the filled loops (not once they are the base surface)
};

/** Services a mode may use while active. */
struct ModeContext {
  commands::Document* document = nullptr;
  commands::LiveSolver* solver = nullptr;          ///< the worker that relaxes the network
  std::function<void(const QString&)> showStatus;  ///< a line in the status bar
  std::function<void()> requestRedraw;
  std::function<void(const NetworkHighlight&)> setHighlight;
  /** Colours the surface by the document's sizing field while true (the packing's brush). */
  std::function<void(bool)> showSizing;
  /** The Sketch mode's transient drawing over the document's sketch. */
  std::function<void(const SketchHighlight&)> setSketchHighlight;
  /** Slice Analogies: the slice curves before and after their analogy (both empty: none). */
  std::function<void(const std::vector<std::vector<Eigen::Vector3d>>&, const std::vector<std::vector<Eigen::Vector3d>>&)>
      setSliceCurves;
  /** Colours the surface by a painted region, one flag per control vertex (empty: plain). */
  std::function<void(const std::vector<char>&)> showRegion;
  /** Where a world point appears on the view, in pixels; and how long a pixel is there. */
  std::function<QPointF(const Eigen::Vector3d&)> toScreen;
  std::function<double(const Eigen::Vector3d&)> pixelSize;
};

/** An interactive layout mode (manual, packing, sketching, slicing, ...). Exclusive: one is
 *  active at a time. Handlers return true when they consumed the event; unconsumed events go
 *  to the camera. */
class LayoutMode {
public:
  virtual ~LayoutMode() = default;
  virtual QString id() const = 0;    ///< stable identifier, e.g. "inspect"
  virtual QString name() const = 0;  ///< shown in the toolbar
  virtual QString toolTip() const { return name(); }
  virtual QString iconName() const { return {}; }  ///< a freedesktop icon theme name
  virtual void activate(ModeContext& context) = 0;
  virtual void deactivate() = 0;
  virtual bool press(const ViewEvent&) { return false; }
  virtual bool drag(const ViewEvent&) { return false; }
  virtual bool release(const ViewEvent&) { return false; }
  virtual bool key(int /*qtKey*/, Qt::KeyboardModifiers) { return false; }
  /** Its properties panel, owned by the mode; may be null. */
  virtual QWidget* panel() { return nullptr; }
  /** Finish whatever runs in the background (the solver) and fold its result into the last
   *  undo step; called before undo, redo, save and mode changes. */
  virtual void settle() {}
  /** Let the solver relax the network around `curves` after an edit made elsewhere (e.g. a
   *  connection the analysis suggested), folding the result into the last undo step. Returns
   *  false when this mode does not run the solver. */
  virtual bool relax(const std::vector<int>& /*curves*/) { return false; }
};

}  // namespace cw::plugins
