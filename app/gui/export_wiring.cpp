#include "app/gui/export_wiring.h"

#include "commands/document.h"
#include "core/fabrication/fabrication.h"
#include "core/fabrication/solid_io.h"
#include "core/solver/embedding_surface.h"
#include "core/surface/limit_surface.h"
#include "views/length_field.h"
#include "views/solid_preview.h"
#include "views/surface_view.h"

#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QMetaObject>
#include <QStandardPaths>
#include <chrono>
#include <exception>

namespace cw::app {
namespace {

/** A near miss is framed with this many millimetres around it at least. */
constexpr double kMinFrameMm = 3.0;

QString curveList(const std::vector<int>& curves) {
  QStringList names;
  for (int c : curves) names << QString::number(c);
  return names.join(", ");
}

/** What the worker hands back to the GUI thread. */
struct Finished {
  views::PrintReportRows rows;
  std::vector<views::PrintIssueRow> issues;
  std::shared_ptr<const views::SolidPreview> preview;
  std::vector<Eigen::Vector3d> markers;  ///< near misses, model units
  double markerRadius = 0.0;
  QString message;
};

Finished finish(const core::FabricationResult& r, const QString& path, double seconds) {
  Finished f;
  const double toModel = 1.0 / r.report.millimetresPerUnit;
  f.rows = printReportRows(r.report, path);
  f.issues = f.rows.issues;
  f.preview = views::SolidPreview::make(r.solid, toModel);  // the heavy copy, off the GUI thread
  for (const core::NearMiss& m : r.report.nearMisses) f.markers.push_back(toModel * m.location());
  f.markerRadius = toModel * r.report.minRodDiameter;
  f.message = QObject::tr("Wrote %1: %2 triangles, %3 part(s), %4 near miss(es) (%5 s)")
                  .arg(QFileInfo(path).fileName())
                  .arg(r.report.triangles)
                  .arg(r.report.parts.size())
                  .arg(r.report.nearMisses.size())
                  .arg(seconds, 0, 'f', 1);
  return f;
}

}  // namespace

core::FabricationOptions fabricationOptionsFor(const views::ExportSettings& s) {
  core::FabricationOptions o;
  o.modelSizeMm = s.sizeMm;
  o.rodRadiusMm = s.rodRadiusMm;
  o.voxelMm = s.rodRadiusMm / s.voxelsPerRadius;
  o.minFeatureMm = s.minFeatureMm;
  o.gapMm = s.gapMm;
  o.mainPartOnly = s.mainPartOnly;
  return o;
}

views::PrintReportRows printReportRows(const core::PrintabilityReport& r, const QString& file) {
  views::PrintReportRows rows;
  rows.file = file;
  const Eigen::Vector3d size = r.boxMax - r.boxMin;
  // Volumes stay in mm³ (what slicers report); lengths follow the displayed unit.
  rows.summary = QObject::tr("%1\nSize %2 x %3 x %4, volume %5 mm³\n%6 triangles, %7 part(s)\nRod diameter %8 "
                             "(printer minimum %9), voxel %10")
                     .arg(QFileInfo(file).fileName())
                     .arg(views::lengthText(size.x(), 1), views::lengthText(size.y(), 1), views::lengthText(size.z(), 1))
                     .arg(r.volume, 0, 'f', 1)
                     .arg(r.triangles)
                     .arg(r.parts.size())
                     .arg(views::lengthText(r.minRodDiameter, 2), views::lengthText(r.minFeature, 2),
                          views::lengthText(r.voxel, 3));
  for (const std::string& w : r.warnings) rows.warnings.push_back(QString::fromStdString(w));
  const double toModel = 1.0 / r.millimetresPerUnit;
  for (std::size_t i = 1; i < r.parts.size(); ++i) {
    const core::SolidPart& p = r.parts[i];
    rows.issues.push_back({QObject::tr("Loose part: curves %1 (%2 mm³)").arg(curveList(p.curves)).arg(p.volume, 0, 'f', 1),
                           toModel * p.centre, toModel * 0.5 * std::max(p.extent, kMinFrameMm), true});
  }
  for (const core::NearMiss& m : r.nearMisses) {
    const QString what = m.curveA == m.curveB ? QObject::tr("curve %1 near itself").arg(m.curveA)
                                               : QObject::tr("curves %1 and %2").arg(m.curveA).arg(m.curveB);
    rows.issues.push_back({QObject::tr("Near miss: %1, %2").arg(what).arg(
                               m.fused() ? QObject::tr("tubes overlap (they fuse)")
                                         : QObject::tr("gap %1").arg(views::lengthText(m.gap, 2))),
                           toModel * m.location(), toModel * std::max(kMinFrameMm, 4 * r.minRodDiameter), true});
  }
  return rows;
}

ExportWiring::ExportWiring(commands::Document& doc, views::PrintPanel& panel, views::SurfaceView& view,
                           QWidget* dialogParent, QObject* parent)
    : QObject(parent), doc_(doc), panel_(panel), view_(view), dialogParent_(dialogParent) {
  connect(&panel_, &views::PrintPanel::exportRequested, this, &ExportWiring::openDialog);
  connect(&panel_, &views::PrintPanel::cancelRequested, this, &ExportWiring::cancel);
  connect(&panel_, &views::PrintPanel::showSolidToggled, this, &ExportWiring::showSolid);
  connect(&panel_, &views::PrintPanel::issueActivated, this, [this](int i) {
    if (i < 0 || i >= static_cast<int>(issues_.size())) return;
    view_.focusOn(issues_[static_cast<std::size_t>(i)].location, issues_[static_cast<std::size_t>(i)].radius);
  });
  connect(&doc_, &commands::Document::documentReset, this, [this] {
    stopWorker();
    last_.reset();
    issues_.clear();
    panel_.clearReport();
    panel_.setStatus(tr("Nothing exported yet."));
    view_.setSolid(nullptr);
    view_.setPrintMarkers({}, 0.0);
  });
  connect(&doc_, &commands::Document::networkChanged, this, [this] {
    if (!issues_.empty() || view_.solidShown()) panel_.setStatus(tr("The network changed since the last export."));
  });
}

ExportWiring::~ExportWiring() {
  // Only the thread: the panel may already be gone (the window deletes its children in order).
  if (cancel_) *cancel_ = true;
  if (worker_.joinable()) worker_.join();
}

views::ExportSettings ExportWiring::defaultSettings() const {
  if (last_) return *last_;
  views::ExportSettings s;
  const core::ProjectParameters& p = doc_.project().parameters;
  s.sizeMm = p.modelSizeMm;
  const auto surface = doc_.mesh().vertexCount() > 0 ? doc_.surface() : nullptr;
  if (surface && surface->scale() > 0) s.rodRadiusMm = p.rodRadius * p.modelSizeMm / surface->scale();
  const QFileInfo project(doc_.filePath());
  const QString folder = doc_.filePath().isEmpty() ? QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation)
                                                   : project.absolutePath();
  const QString base = doc_.filePath().isEmpty() ? QStringLiteral("curvework") : project.completeBaseName();
  s.path = QDir(folder).filePath(base + ".stl");
  return s;
}

void ExportWiring::openDialog() {
  if (running()) return;
  views::ExportDialog dialog(dialogParent_);
  dialog.setSettings(defaultSettings());
  if (dialog.exec() != QDialog::Accepted) return;
  start(dialog.settings());
}

void ExportWiring::stopWorker() {
  if (cancel_) *cancel_ = true;
  if (worker_.joinable()) worker_.join();
  cancel_.reset();
  ++run_;
  panel_.setRunning(false);
}

void ExportWiring::cancel() {
  if (!cancel_) return;
  *cancel_ = true;
  panel_.setStatus(tr("Cancelling..."));
}

void ExportWiring::showSolid(bool shown) {
  view_.setSolidShown(shown);
  panel_.setSolidShown(view_.solidShown());
}

bool ExportWiring::start(const views::ExportSettings& settings) {
  stopWorker();
  const auto surface = doc_.mesh().vertexCount() > 0 ? doc_.surface() : nullptr;
  if (!surface || doc_.network().curveCount() == 0) {
    panel_.setStatus(tr("Nothing to export: the network has no curves."));
    emit exportEnded(false, panel_.statusLabel()->text());
    return false;
  }
  last_ = settings;
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  cancel_ = cancel;
  const int run = ++run_;
  panel_.setRunning(true);
  panel_.setStatus(tr("Exporting %1...").arg(QFileInfo(settings.path).fileName()));
  emit exportStarted();
  // The worker owns copies, so the document can change while it runs.
  worker_ = std::thread([this, cancel, run, network = doc_.network(), surface, params = doc_.project().parameters,
                         settings] {
    std::optional<Finished> done;
    QString error;
    try {
      const auto start = std::chrono::steady_clock::now();
      const core::LimitSurfaceEmbedding embedding(*surface);
      const auto result = core::fabricateSolid(network, embedding, params, fabricationOptionsFor(settings), [&](double f) {
        QMetaObject::invokeMethod(this, [this, run, f] { if (run == run_) panel_.setProgress(f); }, Qt::QueuedConnection);
        return !*cancel;
      });
      if (result && !*cancel) {  // past this point the file is written whole or not at all
        core::writeSolid(result->solid, settings.path.toStdString());
        done = finish(*result, settings.path, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    } catch (...) {  // nothing may leave a worker thread: that would end the program
      error = tr("an unexpected error in the worker");
    }
    auto shared = std::make_shared<std::optional<Finished>>(std::move(done));
    QMetaObject::invokeMethod(this, [this, run, shared, error] {
      if (run != run_) return;  // stopped meanwhile
      if (worker_.joinable()) worker_.join();
      cancel_.reset();
      panel_.setRunning(false);
      QString message;
      if (!error.isEmpty()) message = tr("Export failed: %1").arg(error);
      else if (!*shared) message = tr("Export cancelled: no file was written.");
      if (!message.isEmpty()) {
        panel_.setStatus(message);
        emit exportEnded(false, message);
        return;
      }
      Finished& f = **shared;
      issues_ = f.issues;
      panel_.setProgress(1.0);
      panel_.setReport(f.rows);
      panel_.setStatus(f.message);
      view_.setSolid(f.preview);
      view_.setPrintMarkers(f.markers, f.markerRadius);
      showSolid(true);
      emit exportEnded(true, f.message);
    }, Qt::QueuedConnection);
  });
  return true;
}

}  // namespace cw::app
