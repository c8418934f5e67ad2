#pragma once
#include <QObject>
#include <QThreadPool>
#include <memory>

class QStatusBar;

namespace cw::core { class LimitSurface; }
namespace cw::commands { class Document; }
namespace cw::views { class SurfaceView; struct SurfaceDrawing; }

namespace cw::app {

/** Shows the document's surface in the 3D view at the project's display level. When that
 *  level's tessellations are built already (an open or import builds them on its worker), at
 *  once; otherwise (a new display level) they are built and made into VTK data on a worker,
 *  with a note in the status bar, while the view goes on drawing what it showed, and the GUI
 *  thread only swaps the result in. */
class SurfaceDisplay : public QObject {
  Q_OBJECT
public:
  SurfaceDisplay(commands::Document& doc, views::SurfaceView& view, QStatusBar& status, QObject* parent = nullptr);
  ~SurfaceDisplay() override;

  void refresh();
  /** Colours the surface by the document's sizing field while true (the packing mode's). */
  /** Colours the surface by a painted region (Slice Analogies), one flag per control vertex,
   *  over the sizing field; empty: the sizing field (if shown) or the plain surface again. */
  void setRegion(const std::vector<char>& region);
  void setSizingShown(bool shown);
  bool sizingShown() const { return sizingShown_; }
  /** A surface is being prepared on the worker. */
  bool preparing() const { return pendingSurface_ != nullptr; }

signals:
  /** The view shows a surface the worker prepared. */
  void shown();

private:
  void prepareInBackground(std::shared_ptr<const core::LimitSurface> surface, int level);
  void adopt(const std::shared_ptr<const core::LimitSurface>& surface, int level,
             const std::shared_ptr<const views::SurfaceDrawing>& drawing, const QString& error);

  /** The sizing field on the view, or nothing, as sizingShown_ says. */
  void showSizing();

  commands::Document& doc_;
  std::vector<double> region_;  ///< 1 inside, 0 outside; empty: none shown
  bool sizingShown_ = false;
  views::SurfaceView& view_;
  QStatusBar& status_;
  const core::LimitSurface* pendingSurface_ = nullptr;
  int pendingLevel_ = -1;
  QThreadPool pool_;  // last: destroyed first, so it waits for the worker while the rest is whole
};

}  // namespace cw::app
