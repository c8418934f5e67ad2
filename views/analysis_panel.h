#pragma once
#include "core/project/project_settings.h"

#include <Eigen/Core>
#include <QString>
#include <QWidget>
#include <vector>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QVBoxLayout;

namespace cw::views {

class PlotWidget;

/** What the designer sets before a structural analysis (lengths in mm), as a project keeps it. */
using AnalysisSettings = core::AnalysisParameters;

/** A weak spot as the panel lists it: plain data, so the panel needs no analysis types. */
struct AnalysisWeakSpotRow {
  double score = 0.0;
  int mode = -1;                                       ///< 0-based deformation mode
  int curveA = -1, curveB = -1;                        ///< the network curves it links
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< in model units, for the 3D view
  double radius = 0.0;                                 ///< a neighbourhood to frame, model units
};

/** The figures of one finished analysis, as the panel shows them. */
struct AnalysisResultRows {
  std::vector<double> eigenvalues;  ///< ascending, 1/s^2, deformation modes only
  std::vector<AnalysisWeakSpotRow> weakSpots;  ///< ranked, highest score first
  int rigidModesExcluded = 0;
  int virtualEdgeCount = 0;
  int contactCount = 0;  ///< touching curves fused without a connection
  double peakScore = 0.0, meanScore = 0.0;
};

/** The Analysis dock: settings, Run/Cancel with progress, the eigenvalue spectrum (log y) and
 *  the ranked weak spots. It only asks and shows; the app runs the analysis. */
class AnalysisPanel : public QWidget {
  Q_OBJECT
public:
  explicit AnalysisPanel(QWidget* parent = nullptr);

  AnalysisSettings settings() const;
  void setSettings(const AnalysisSettings& s);

  /** Running: Run disabled, Cancel enabled, progress shown. */
  void setRunning(bool running);
  bool running() const { return running_; }
  /** fraction in [0, 1]. */
  void setProgress(double fraction);
  void setStatus(const QString& text);
  void setResult(const AnalysisResultRows& result);
  void clearResult();
  /** The heatmap's colour interval (scores at or below lo are blue, at or above hi red). */
  void setColourRange(double lo, double hi);
  double colourMin() const;
  double colourMax() const;
  /** The mode to animate, 1-based; 0 shows none. */
  int shownMode() const;
  void setShownMode(int mode);
  double modeAmplitudeMm() const;

  // For tests and wiring.
  PlotWidget* spectrumPlot() const { return spectrum_; }
  QListWidget* weakSpotList() const { return weakSpots_; }
  QComboBox* materialBox() const { return material_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* cancelButton() const { return cancel_; }
  QPushButton* keepButton() const { return keep_; }
  QPushButton* compareButton() const { return compare_; }
  QPushButton* connectSpotButton() const { return connectSpot_; }
  QPushButton* convertContactsButton() const { return convertContacts_; }
  /** Whether a snapshot A is kept (enables Compare once there is a result). */
  void setSnapshotKept(bool kept);
  QProgressBar* progressBar() const { return progress_; }
  QLabel* statusLabel() const { return status_; }
  const AnalysisResultRows& result() const { return result_; }

signals:
  void runRequested(const cw::views::AnalysisSettings& settings);
  void cancelRequested();
  /** Keep the current result as snapshot A (before). */
  void keepRequested();
  /** Show A against the current result (B) side by side. */
  void compareRequested();
  /** A weak spot was clicked (index into result().weakSpots). */
  void weakSpotActivated(int index);
  /** Add the connection the weak spot suggests (index into result().weakSpots). */
  void connectWeakSpotRequested(int index);
  /** Turn the fused contacts into explicit connections. */
  void convertContactsRequested();
  /** The designer changed the heatmap's colour interval. */
  void colourRangeChanged(double lo, double hi);
  /** Animate the network along `mode` (1-based; 0 stops), peak displacement in mm. */
  void modeViewChanged(int mode, double amplitudeMm);

private:
  void buildSettings(QVBoxLayout* layout);
  void buildRunControls(QVBoxLayout* layout);
  void buildResultViews(QVBoxLayout* layout);
  void buildWeakSpots(QVBoxLayout* layout);

  void applyMaterialChoice(int index);
  void showMatchingMaterial();

  QComboBox* material_;
  QDoubleSpinBox *radius_, *youngs_, *poisson_, *density_, *rod_, *colourLo_, *colourHi_;
  QSpinBox *modes_, *shownMode_;
  QDoubleSpinBox* amplitude_;
  QPushButton *run_, *cancel_, *keep_, *compare_, *connectSpot_, *convertContacts_;
  QProgressBar* progress_;
  QLabel* status_;
  PlotWidget* spectrum_;
  QListWidget* weakSpots_;
  AnalysisResultRows result_;
  bool running_ = false;
  bool kept_ = false;
};

}  // namespace cw::views
