#pragma once
#include "core/analysis/material_presets.h"
#include "core/solver/network.h"
#include "views/analysis_panel.h"
#include "views/scored_segment.h"

#include <QObject>
#include <QTimer>
#include <vector>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>

namespace cw::commands { class Document; }
namespace cw::views { class AnalysisComparison; class SurfaceView; }
namespace cw::core { class LimitSurface; struct ProjectParameters; struct StabilityReport; }

namespace cw::app {

/** One finished structural analysis of the document's network, kept app-side (not saved in
 *  the project): the core report plus the scale that maps its millimetres back to the model. */
struct AnalysisOutcome {
  std::shared_ptr<const core::StabilityReport> report;
  std::shared_ptr<const core::Network> network;  ///< the network as analysed
  double millimetresPerUnit = 1.0;
  views::AnalysisResultRows rows;
  std::vector<views::ScoredSegment> segments;  ///< the virtual edges in model units, scored
  /** Per weak spot, the connection across it (between its two curve sites). */
  std::vector<core::Connection> suggestedConnections;
  /** The contacts the analysis fused, as connections between different curves. */
  std::vector<core::Connection> contactConnections;
};

/** Runs the structural analysis exactly as the panel and the GUI do: the network on the limit
 *  surface converted to rods in mm, heat-method geodesics, analyzeStability. std::nullopt when
 *  `progress` returns false. Throws core::InputError for bad input. */
std::optional<AnalysisOutcome> runStabilityAnalysis(const core::Network& network,
                                                    std::shared_ptr<const core::LimitSurface> surface,
                                                    const core::ProjectParameters& parameters,
                                                    const views::AnalysisSettings& settings,
                                                    const std::function<bool(double)>& progress = {});

/** The panel's defaults for a document: 5% of the printed size as search radius, the
 *  document's rod radius in mm, PA12. */
views::AnalysisSettings defaultAnalysisSettings(const core::ProjectParameters& parameters,
                                                const core::LimitSurface* surface);

/** Connects the Analysis dock to the document: Run takes a copy of the network, surface and
 *  parameters and analyses them on a worker thread; progress, results and errors come back
 *  queued to the GUI thread; the result's virtual edges are drawn as a heatmap in the 3D view
 *  and a clicked weak spot is framed there. Cancel (or a new document) stops the worker at its next progress
 *  report. */
class AnalysisWiring : public QObject {
  Q_OBJECT
public:
  AnalysisWiring(commands::Document& doc, views::AnalysisPanel& panel, views::SurfaceView& view,
                 QObject* parent = nullptr);
  ~AnalysisWiring() override;

  /** The last finished analysis, or null. */
  const AnalysisOutcome* outcome() const { return outcome_.get(); }
  /** The network changed since the result: its heatmap is hidden until the next run (or an
   *  undo back to the analysed network). */
  bool resultStale() const { return stale_; }
  /** Nodal displacements (mm) of the shown mode as animated, scaled to the amplitude; empty
   *  when no mode is shown. */
  const std::vector<Eigen::Vector3d>& shownDisplacement() const { return displacement_; }
  int animationFrames() const { return frames_; }
  /** The material a project that remembers none starts with (Preferences). */
  void setDefaultMaterial(const core::MaterialPreset& material);
  /** Snapshot A of a before/after comparison, or null. */
  const AnalysisOutcome* snapshotA() const { return snapshotA_ ? &*snapshotA_ : nullptr; }
  /** The before/after window, null until first shown. */
  views::AnalysisComparison* comparison() const { return comparison_; }

signals:
  /** A run ended: finished with a result, cancelled, or failed. */
  void runEnded();
  /** The designer asked for connections the analysis suggests (a weak spot's, or the fused
   *  contacts'), checked against the document's network; the receiver adds them as one undo
   *  step named `text` and lets the solver join them. */
  void connectionsRequested(const std::vector<cw::core::Connection>& connections, const QString& text);

private:
  void start(const views::AnalysisSettings& settings);
  void stopWorker();
  void refreshDefaults();
  /** The project's remembered settings, or the defaults for its surface and material. */
  void settingsForNewDocument();
  void drawHeatmap();
  void showMode(int mode, double amplitudeMm);
  void drawModeFrame();
  void showComparison();
  /** Adds `connections` to the document's network as one edit, or says why not. */
  void requestConnections(const std::vector<core::Connection>& connections, const QString& text);

  commands::Document& doc_;
  views::AnalysisPanel& panel_;
  views::SurfaceView& view_;
  std::thread worker_;
  std::shared_ptr<std::atomic<bool>> cancel_;
  std::unique_ptr<AnalysisOutcome> outcome_;
  bool stale_ = false;  ///< the document's network is no longer the analysed one: no heatmap
  std::vector<Eigen::Vector3d> displacement_;
  QTimer* animation_ = nullptr;
  double phase_ = 0.0;
  int frames_ = 0;
  std::optional<AnalysisOutcome> snapshotA_;
  views::AnalysisComparison* comparison_ = nullptr;
  core::MaterialPreset defaultMaterial_ = core::materialPresets().front();
  int run_ = 0;  ///< serial of the current run; stale reports from a stopped one are dropped
};

}  // namespace cw::app
