#include "app/gui/analysis_wiring.h"

#include "commands/document.h"
#include "core/analysis/network_analysis.h"
#include "core/analysis/rod_contacts.h"
#include "core/analysis/rod_energy.h"
#include "core/analysis/stability_analysis.h"
#include "core/solver/embedding_surface.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "views/analysis_comparison.h"
#include "views/network_display.h"
#include "views/surface_view.h"
#include "views/virtual_edge_paths.h"

#include <QApplication>
#include <QMetaObject>
#include <algorithm>
#include <cmath>
#include <exception>

namespace cw::app {

namespace {


views::AnalysisResultRows rowsOf(const core::StabilityReport& r, double mmPerUnit, double searchRadiusMm) {
  views::AnalysisResultRows rows;
  rows.eigenvalues.assign(r.modal.eigenvalues.data(), r.modal.eigenvalues.data() + r.modal.eigenvalues.size());
  rows.rigidModesExcluded = r.modal.rigidModesExcluded;
  rows.virtualEdgeCount = static_cast<int>(r.virtualEdges.size());
  rows.peakScore = r.scores.peak;
  rows.meanScore = r.scores.mean;
  for (const core::WeakSpot& w : r.weakSpots) {
    views::AnalysisWeakSpotRow row;
    row.score = w.score;
    row.mode = w.mode;
    row.curveA = w.a.curve;
    row.curveB = w.b.curve;
    row.location = w.location / mmPerUnit;  // rods are the network scaled to mm, nothing else
    row.radius = searchRadiusMm / mmPerUnit;
    rows.weakSpots.push_back(row);
  }
  return rows;
}

}  // namespace

views::AnalysisSettings defaultAnalysisSettings(const core::ProjectParameters& parameters,
                                                const core::LimitSurface* surface) {
  const double mmPerUnit = surface && surface->scale() > 0 ? parameters.modelSizeMm / surface->scale() : 1.0;
  return core::defaultAnalysisParameters(parameters.modelSizeMm, parameters.rodRadius * mmPerUnit);
}

std::optional<AnalysisOutcome> runStabilityAnalysis(const core::Network& network,
                                                    std::shared_ptr<const core::LimitSurface> surface,
                                                    const core::ProjectParameters& parameters,
                                                    const views::AnalysisSettings& settings,
                                                    const std::function<bool(double)>& progress) {
  if (!surface) throw core::InputError("there is no surface to analyse on");
  if (network.curveCount() == 0) throw core::InputError("the network has no curves to analyse");
  const core::NetworkAnalysisSetup setup = core::analysisSetup(settings, parameters.modelSizeMm, *surface);
  if (progress && !progress(0.0)) return std::nullopt;
  const core::PreparedNetwork prepared(network, *surface, setup);  // not cancellable: check after
  if (progress && !progress(0.0)) return std::nullopt;
  core::ModalOptions modal;
  modal.modeCount = settings.modeCount;
  auto report = core::analyzeNetwork(prepared, modal, core::StabilityOptions{}.weakSpotCount, progress);
  if (!report) return std::nullopt;
  const core::NetworkRods& rods = prepared.rods();
  AnalysisOutcome out;
  out.network = std::make_shared<const core::Network>(network);
  out.millimetresPerUnit = rods.millimetresPerUnit;
  out.rows = rowsOf(*report, rods.millimetresPerUnit, settings.searchRadiusMm);
  out.segments = views::virtualEdgePaths(*report, rods.input.rodRadius, out.millimetresPerUnit);
  for (const core::WeakSpot& w : report->weakSpots)
    out.suggestedConnections.push_back({w.a.curve, rods.restArcLength(w.a), w.b.curve, rods.restArcLength(w.b)});
  for (const core::Connection& c : core::contactsToConnections(rods, core::findContacts(rods.input)))
    if (c.curveA != c.curveB) out.contactConnections.push_back(c);  // a self-contact cannot be a connection
  out.rows.contactCount = static_cast<int>(out.contactConnections.size());
  out.report = std::make_shared<const core::StabilityReport>(std::move(*report));
  return out;
}

AnalysisWiring::AnalysisWiring(commands::Document& doc, views::AnalysisPanel& panel, views::SurfaceView& view,
                               QObject* parent)
    : QObject(parent), doc_(doc), panel_(panel), view_(view) {
  connect(&panel_, &views::AnalysisPanel::colourRangeChanged, this, &AnalysisWiring::drawHeatmap);
  connect(&panel_, &views::AnalysisPanel::modeViewChanged, this, &AnalysisWiring::showMode);
  connect(&panel_, &views::AnalysisPanel::keepRequested, this, [this] {
    if (!outcome_) return;
    snapshotA_ = *outcome_;
    panel_.setSnapshotKept(true);
    panel_.setStatus(tr("Kept as A (peak score %1). Edit the network and Run again for B.")
                         .arg(snapshotA_->rows.peakScore, 0, 'g', 4));
  });
  connect(&panel_, &views::AnalysisPanel::compareRequested, this, &AnalysisWiring::showComparison);
  connect(&panel_, &views::AnalysisPanel::connectWeakSpotRequested, this, [this](int i) {
    if (!outcome_ || i < 0 || i >= static_cast<int>(outcome_->suggestedConnections.size())) return;
    requestConnections({outcome_->suggestedConnections[static_cast<std::size_t>(i)]}, tr("Connect Weak Spot"));
  });
  connect(&panel_, &views::AnalysisPanel::convertContactsRequested, this, [this] {
    if (outcome_) requestConnections(outcome_->contactConnections, tr("Convert Contacts to Connections"));
  });
  animation_ = new QTimer(this);
  animation_->setInterval(40);
  connect(animation_, &QTimer::timeout, this, &AnalysisWiring::drawModeFrame);
  connect(&panel_, &views::AnalysisPanel::weakSpotActivated, this, [this](int i) {
    if (!outcome_ || i < 0 || i >= static_cast<int>(outcome_->rows.weakSpots.size())) return;
    const views::AnalysisWeakSpotRow& w = outcome_->rows.weakSpots[static_cast<std::size_t>(i)];
    view_.focusOn(w.location, w.radius);
  });
  connect(&panel_, &views::AnalysisPanel::runRequested, this, &AnalysisWiring::start);
  connect(&panel_, &views::AnalysisPanel::cancelRequested, this, [this] {
    if (cancel_) *cancel_ = true;
    panel_.setStatus(tr("Cancelling..."));
  });
  // Settings follow the document until the designer runs; a new document drops the old result.
  connect(&doc_, &commands::Document::documentReset, this, [this] {
    stopWorker();
    outcome_.reset();
    stale_ = false;
    snapshotA_.reset();
    panel_.setSnapshotKept(false);
    if (comparison_) comparison_->hide();
    panel_.clearResult();
    drawHeatmap();
    panel_.setStatus(tr("Not run yet."));
    settingsForNewDocument();
  });
  connect(&doc_, &commands::Document::networkChanged, this, [this] {
    if (!outcome_) return;
    const bool stale = !(*outcome_->network == doc_.network());
    if (stale == stale_) return;
    stale_ = stale;
    drawHeatmap();
    panel_.setStatus(stale ? tr("The network changed since this analysis: Run again for its heatmap.")
                           : tr("The network is the analysed one again."));
  });
  connect(&doc_, &commands::Document::parametersChanged, this, &AnalysisWiring::refreshDefaults);
  connect(&doc_, &commands::Document::meshChanged, this, &AnalysisWiring::refreshDefaults);
  settingsForNewDocument();
}

AnalysisWiring::~AnalysisWiring() {
  // Only the thread: the panel may already be gone (the window deletes its children in order).
  if (cancel_) *cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

void AnalysisWiring::setDefaultMaterial(const core::MaterialPreset& material) {
  defaultMaterial_ = material;
  if (!doc_.settings().analysis && !panel_.running()) settingsForNewDocument();
}

void AnalysisWiring::settingsForNewDocument() {
  if (panel_.running()) return;
  if (const auto& saved = doc_.settings().analysis) {  // the project remembers its last run
    panel_.setSettings(*saved);
    return;
  }
  const auto surface = doc_.mesh().vertexCount() > 0 ? doc_.surface() : nullptr;
  views::AnalysisSettings s = defaultAnalysisSettings(doc_.project().parameters, surface.get());
  s.youngsModulusMpa = defaultMaterial_.youngsModulusMpa;
  s.poissonRatio = defaultMaterial_.poissonRatio;
  s.densityGPerCm3 = defaultMaterial_.densityGPerCm3;
  panel_.setSettings(s);
}

void AnalysisWiring::refreshDefaults() {
  if (panel_.running()) return;
  const auto surface = doc_.mesh().vertexCount() > 0 ? doc_.surface() : nullptr;
  views::AnalysisSettings s = defaultAnalysisSettings(doc_.project().parameters, surface.get());
  const views::AnalysisSettings current = panel_.settings();
  s.modeCount = current.modeCount;  // not document-derived: keep what the designer chose
  s.youngsModulusMpa = current.youngsModulusMpa;
  s.poissonRatio = current.poissonRatio;
  s.densityGPerCm3 = current.densityGPerCm3;
  panel_.setSettings(s);
}

void AnalysisWiring::drawHeatmap() {
  if (!outcome_ || stale_) {
    view_.setVirtualEdges({}, 0.0, 1.0);
    return;
  }
  view_.setVirtualEdges(outcome_->segments, panel_.colourMin(), panel_.colourMax());
}

void AnalysisWiring::showMode(int mode, double amplitudeMm) {
  displacement_.clear();
  animation_->stop();
  view_.setModeShape({});
  if (!outcome_ || mode < 1 || mode > outcome_->report->modal.modes.cols()) return;
  displacement_ = core::nodeDisplacements(*outcome_->report->model, outcome_->report->modal.modes.col(mode - 1));
  double largest = 0.0;
  for (const Eigen::Vector3d& u : displacement_) largest = std::max(largest, u.norm());
  if (largest > 0)
    for (Eigen::Vector3d& u : displacement_) u *= amplitudeMm / largest;
  phase_ = 0.5 * M_PI;  // the first frame at full displacement
  drawModeFrame();
  animation_->start();
}

void AnalysisWiring::drawModeFrame() {
  if (!outcome_ || displacement_.empty()) return;
  const core::RodModel& model = *outcome_->report->model;
  const double s = std::sin(phase_);
  std::vector<std::vector<Eigen::Vector3d>> lines;
  for (const core::RodCurve& c : model.curves()) {
    std::vector<Eigen::Vector3d> line;
    for (int n : c.nodes) line.push_back((model.nodes()[n].rest + s * displacement_[n]) / outcome_->millimetresPerUnit);
    if (c.closed && !line.empty()) line.push_back(line.front());
    lines.push_back(std::move(line));
  }
  view_.setModeShape(lines);
  phase_ += 0.25;
  ++frames_;
}

void AnalysisWiring::showComparison() {
  if (!outcome_ || !snapshotA_) return;
  if (!comparison_) {
    comparison_ = new views::AnalysisComparison(&panel_);
    comparison_->setWindowFlag(Qt::Window);  // its own window: two 3D views need room
  }
  comparison_->setSurface(doc_.surface(), doc_.project().parameters.displaySubdivisionLevel);
  // One scale for both, so equal colours mean equal scores: robust, as the main heatmap's. The
  // histogram covers the same range, its last bin also counting the scores above.
  const double upper = std::max(views::robustUpperScore(snapshotA_->segments), views::robustUpperScore(outcome_->segments));
  constexpr int kBins = 30;
  const auto surface = doc_.surface();
  auto side = [&](const AnalysisOutcome& o, const QString& name) {
    const core::StabilitySummary s = core::summarize(o.report->scores, kBins, upper);
    views::ComparisonSide out;
    out.caption = tr("%1: curves %2, connections %3, peak score %4")
                      .arg(name)
                      .arg(o.network->curveCount())
                      .arg(o.network->connections().size())
                      .arg(s.peak, 0, 'g', 4);
    if (surface && surface->faceCount() == o.network->faceCount())  // a mesh change leaves A without tubes
      out.network = views::makeNetworkDisplay(*o.network, *surface, {}, o.network->parameters().rodRadius);
    out.segments = o.segments;
    out.peak = s.peak;
    out.meanPeak = s.meanPeak;
    out.histogram = s.histogram;
    return out;
  };
  comparison_->setSides(side(*snapshotA_, tr("A (before)")), side(*outcome_, tr("B (after)")), upper, upper);
  comparison_->show();
  comparison_->raise();
}

void AnalysisWiring::requestConnections(const std::vector<core::Connection>& connections, const QString& text) {
  if (connections.empty()) return;
  // Sites name curves and rest arc lengths: valid while the curves are the analysed ones.
  const core::Network& now = doc_.network();
  bool sameCurves = now.curveCount() == outcome_->network->curveCount();
  for (int c = 0; sameCurves && c < now.curveCount(); ++c)
    sameCurves = now.curve(c).rest == outcome_->network->curve(c).rest;
  if (!sameCurves) {
    panel_.setStatus(tr("The curves changed since this analysis: run it again first."));
    return;
  }
  try {
    core::Network check = now;
    for (const core::Connection& c : connections) check.addConnection(c);
  } catch (const core::InputError& e) {
    panel_.setStatus(tr("Cannot connect: %1").arg(QString::fromUtf8(e.what())));  // nothing changed
    return;
  }
  emit connectionsRequested(connections, text);
  panel_.setStatus(tr("Added %n connection(s). Run again to see what the edit bought.", nullptr,
                      static_cast<int>(connections.size())));
}

void AnalysisWiring::stopWorker() {
  if (cancel_) *cancel_ = true;
  if (worker_.joinable()) worker_.join();
  cancel_.reset();
  ++run_;
  panel_.setRunning(false);
}

void AnalysisWiring::start(const views::AnalysisSettings& settings) {
  stopWorker();
  const auto surface = doc_.mesh().vertexCount() > 0 ? doc_.surface() : nullptr;
  if (!surface || doc_.network().curveCount() == 0) {
    panel_.setStatus(tr("Nothing to analyse: the network has no curves."));
    emit runEnded();
    return;
  }
  try {
    doc_.setAnalysisSettings(settings);  // the project remembers what it was analysed with
  } catch (const core::InputError& e) {
    panel_.setStatus(tr("Cannot analyse: %1").arg(QString::fromUtf8(e.what())));
    emit runEnded();
    return;
  }
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  cancel_ = cancel;
  const int run = ++run_;
  panel_.setRunning(true);
  panel_.setStatus(tr("Analysing..."));
  // The worker owns copies, so the document can change while it runs.
  worker_ = std::thread([this, cancel, run, network = doc_.network(), surface, params = doc_.project().parameters,
                         settings] {
    std::optional<AnalysisOutcome> result;
    QString error;
    try {
      result = runStabilityAnalysis(network, surface, params, settings, [this, cancel, run](double f) {
        QMetaObject::invokeMethod(this, [this, run, f] {
          if (run == run_) panel_.setProgress(f);
        }, Qt::QueuedConnection);
        return !*cancel;
      });
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    } catch (...) {  // nothing may leave a worker thread: that would end the program
      error = tr("an unexpected error in the worker");
    }
    auto shared = std::make_shared<std::optional<AnalysisOutcome>>(std::move(result));
    QMetaObject::invokeMethod(this, [this, run, shared, error] {
      if (run != run_) return;  // stopped meanwhile
      if (worker_.joinable()) worker_.join();
      cancel_.reset();
      panel_.setRunning(false);
      // Run and Cancel turn disabled, and focus would fall to the next field of the panel,
      // which then takes the keys meant for the window (Ctrl+Shift+P): back to the 3D view.
      QWidget* focus = QApplication::focusWidget();
      if (!focus || panel_.isAncestorOf(focus)) view_.setFocus(Qt::OtherFocusReason);
      if (!error.isEmpty()) {
        panel_.setStatus(tr("Analysis failed: %1").arg(error));
      } else if (!*shared) {
        panel_.setStatus(tr("Analysis cancelled."));
      } else {
        outcome_ = std::make_unique<AnalysisOutcome>(std::move(**shared));
        stale_ = !(*outcome_->network == doc_.network());  // edited while it ran
        panel_.setProgress(1.0);
        panel_.setResult(outcome_->rows);
        // Up to the 99th percentile, the few above saturated: over [0, peak] one outlier would
        // leave the whole web one blue. The scalar bar still names the peak.
        panel_.setColourRange(0.0, views::robustUpperScore(outcome_->segments));
        drawHeatmap();
        if (comparison_ && comparison_->isVisible()) showComparison();  // B is the new result
      }
      emit runEnded();
    }, Qt::QueuedConnection);
  });
}

}  // namespace cw::app
