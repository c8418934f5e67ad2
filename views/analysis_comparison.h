#pragma once
#include "views/network_display.h"
#include "views/scored_segment.h"

#include <QWidget>
#include <memory>
#include <vector>

class QLabel;

namespace cw::core { class LimitSurface; }

namespace cw::views {

class PlotWidget;
class SurfaceView;

/** One side of a before/after comparison: the network as it was analysed, its heatmap and
 *  summary figures. */
struct ComparisonSide {
  QString caption;                ///< e.g. "A - before: 12 curves, 4 connections"
  NetworkDisplay network;
  std::vector<ScoredSegment> segments;
  double peak = 0.0;              ///< peak score
  double meanPeak = 0.0;          ///< mean of the per-edge peaks
  std::vector<int> histogram;     ///< edge scores over [0, histogramUpper]
};

/** Before (A) and after (B) side by side: two 3D views, each captioned and drawing its own
 *  network under its heatmap, with linked cameras and one colour scale; the summary figures
 *  with their change, and both score histograms in one plot. */
class AnalysisComparison : public QWidget {
  Q_OBJECT
public:
  explicit AnalysisComparison(QWidget* parent = nullptr);

  void setSurface(std::shared_ptr<const core::LimitSurface> surface, int subdivisionLevel);
  /** Shows both sides coloured over [0, colourMax]; the histograms cover [0, histogramUpper]. */
  void setSides(const ComparisonSide& a, const ComparisonSide& b, double colourMax, double histogramUpper);

  SurfaceView* viewA() const { return a_; }
  SurfaceView* viewB() const { return b_; }
  QLabel* captionA() const { return captionA_; }
  QLabel* captionB() const { return captionB_; }
  QLabel* summaryLabel() const { return summary_; }
  PlotWidget* histogramPlot() const { return histogram_; }

private:
  SurfaceView *a_, *b_;
  QLabel *captionA_, *captionB_;
  QLabel* summary_;
  PlotWidget* histogram_;
};

}  // namespace cw::views
