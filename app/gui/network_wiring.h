#pragma once
#include "plugins/layout_mode.h"

#include <Eigen/Core>
#include <QObject>
#include <memory>
#include <vector>

class QLabel;

namespace cw::core { class LimitSurface; }
namespace cw::commands { class Document; class LiveSolver; struct NetworkChange; }
namespace cw::views { class PlotWidget; class SurfaceView; }

namespace cw::app {

/** Keeps the 3D view's curve network in step with the document (edits, undo, live solver
 *  steps), shows the solver's pace in the status bar and plots energy per iteration. */
class NetworkWiring : public QObject {
  Q_OBJECT
public:
  NetworkWiring(commands::Document& doc, commands::LiveSolver& solver, views::SurfaceView& view,
                views::PlotWidget& energyPlot, QLabel& solverStatus, QObject* parent = nullptr);

  /** Redraws with another highlight; the curves are not evaluated again. */
  void setHighlight(const plugins::NetworkHighlight& highlight);
  /** Redraws the network from the document, every curve evaluated anew. */
  void refresh();
  /** How many curves the last redraw evaluated on the surface here (an edit: those it moved). */
  int curvesEvaluatedByLastDraw() const { return lastEvaluated_; }
  /** How many moved curves the last redraw took as the live solver's worker evaluated them. */
  int curvesTakenFromSolverByLastDraw() const { return lastTakenFromSolver_; }

private:
  void onNetworkChanged(const commands::NetworkChange& change);
  void onStepped();
  /** Composes the display from the kept curve points (evaluating those missing) and hands it
   *  to the view. */
  void draw();

  commands::Document& doc_;
  commands::LiveSolver& solver_;
  views::SurfaceView& view_;
  views::PlotWidget& plot_;
  QLabel& status_;
  plugins::NetworkHighlight highlight_;
  int lastIteration_ = -1;
  // Every curve's display points, kept between changes, and what they were evaluated on; an
  // empty list is a curve still to evaluate.
  std::vector<std::vector<Eigen::Vector3d>> points_;
  std::shared_ptr<const core::LimitSurface> pointsSurface_;
  double pointsRadius_ = 0.0;
  int lastEvaluated_ = 0;
  int lastTakenFromSolver_ = 0;
};

}  // namespace cw::app
