#pragma once
#include "plugins/layout_mode.h"

#include <QObject>

class QLabel;

namespace cw::commands { class Document; class LiveSolver; }
namespace cw::views { class PlotWidget; class SurfaceView; }

namespace cw::app {

/** Keeps the 3D view's curve network in step with the document (edits, undo, live solver
 *  steps), shows the solver's pace in the status bar and plots energy per iteration. */
class NetworkWiring : public QObject {
  Q_OBJECT
public:
  NetworkWiring(commands::Document& doc, commands::LiveSolver& solver, views::SurfaceView& view,
                views::PlotWidget& energyPlot, QLabel& solverStatus, QObject* parent = nullptr);

  void setHighlight(const plugins::NetworkHighlight& highlight);
  /** Redraws the network from the document. */
  void refresh();

private:
  void onStepped();

  commands::Document& doc_;
  commands::LiveSolver& solver_;
  views::SurfaceView& view_;
  views::PlotWidget& plot_;
  QLabel& status_;
  plugins::NetworkHighlight highlight_;
  int lastIteration_ = -1;
};

}  // namespace cw::app
