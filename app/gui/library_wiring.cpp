#include "app/gui/library_wiring.h"

#include "commands/document.h"
#include "core/util/input_error.h"
#include "views/curve_library_dock.h"

#include <QFileInfo>

namespace cw::app {
namespace {

Eigen::Vector2d vec(QPointF p) { return {p.x(), p.y()}; }

}  // namespace

void connectLibraryDock(views::CurveLibraryDock* dock, commands::Document* doc,
                        std::function<void(const QString&, const QString&)> report,
                        std::function<void(const QString&)> status) {
  using views::CurveLibraryDock;
  // Runs an edit; on refusal reports it and shows the document's library again, so no widget
  // keeps a value the document did not take.
  auto guard = [dock, doc, report](const QString& title, const std::function<void()>& edit) {
    try {
      edit();
    } catch (const core::InputError& e) {
      dock->setLibrary(doc->library());
      report(title, QString::fromUtf8(e.what()));
    }
  };
  auto select = [dock](int index) { dock->setCurrentCurve(index); };

  QObject::connect(dock, &CurveLibraryDock::newCurveRequested, dock, [=] {
    guard(QObject::tr("Add Curve"), [&] {
      core::LibraryCurve c;
      c.name = "Curve";
      select(doc->addLibraryCurve(c));
    });
  });
  QObject::connect(dock, &CurveLibraryDock::presetRequested, dock, [=](const QString& name) {
    guard(QObject::tr("Add Curve"), [&] { select(doc->addPresetCurve(name)); });
  });
  QObject::connect(dock, &CurveLibraryDock::analogyExampleRequested, dock, [=](const QString& name) {
    guard(QObject::tr("Add Example Pair"), [&] { select(doc->addAnalogyExample(name)); });
  });
  QObject::connect(dock, &CurveLibraryDock::analogyRequested, dock,
                   [=](int a, int aPrime, int b, const core::AnalogyOptions& options) {
                     guard(QObject::tr("Curve Analogy"), [&] { select(doc->addAnalogyCurve(a, aPrime, b, options)); });
                   });
  QObject::connect(dock, &CurveLibraryDock::duplicateRequested, dock, [=](int i) {
    guard(QObject::tr("Duplicate Curve"), [&] { select(doc->duplicateLibraryCurve(i)); });
  });
  QObject::connect(dock, &CurveLibraryDock::renameRequested, dock, [=](int i, const QString& name) {
    guard(QObject::tr("Rename Curve"), [&] { doc->renameLibraryCurve(i, name); });
  });
  QObject::connect(dock, &CurveLibraryDock::deleteRequested, dock, [=](int i) {
    guard(QObject::tr("Delete Curve"), [&] { doc->deleteLibraryCurve(i); });
  });
  QObject::connect(dock, &CurveLibraryDock::moveRequested, dock, [=](int from, int to) {
    guard(QObject::tr("Reorder Curves"), [&] {
      doc->moveLibraryCurve(from, to);
      select(to);
    });
  });
  QObject::connect(dock, &CurveLibraryDock::closedToggled, dock, [=](int i, bool closed) {
    guard(QObject::tr("Open or Close Curve"), [&] { doc->setCurveClosed(i, closed); });
  });
  QObject::connect(dock, &CurveLibraryDock::splineTypeChanged, dock, [=](int i, core::SplineType type) {
    guard(QObject::tr("Spline Type"), [&] { doc->setCurveSplineType(i, type); });
  });
  QObject::connect(dock, &CurveLibraryDock::sampleCountChanged, dock, [=](int i, int n) {
    guard(QObject::tr("Sample Count"), [&] { doc->setCurveSampleCount(i, n); });
  });
  QObject::connect(dock, &CurveLibraryDock::controlPointAdded, dock, [=](int c, QPointF p) {
    guard(QObject::tr("Add Point"), [&] { doc->addControlPoint(c, vec(p)); });
  });
  QObject::connect(dock, &CurveLibraryDock::controlPointInserted, dock, [=](int c, int i, QPointF p) {
    guard(QObject::tr("Insert Point"), [&] { doc->insertControlPoint(c, i, vec(p)); });
  });
  QObject::connect(dock, &CurveLibraryDock::controlPointMoved, dock, [=](int c, int i, QPointF p, int serial) {
    guard(QObject::tr("Move Point"), [&] { doc->moveControlPoint(c, i, vec(p), serial); });
  });
  QObject::connect(dock, &CurveLibraryDock::controlPointDeleted, dock, [=](int c, int i) {
    guard(QObject::tr("Delete Point"), [&] { doc->deleteControlPoint(c, i); });
  });
  QObject::connect(dock, &CurveLibraryDock::importSvgRequested, dock, [=](const QString& path) {
    guard(QObject::tr("Import SVG"), [&] {
      const int first = doc->library().size();
      QStringList warnings;
      const QStringList names = doc->importSvgCurves(path, &warnings);
      select(first);
      QString message = QObject::tr("Imported %1 curve(s) from %2").arg(names.size()).arg(QFileInfo(path).fileName());
      if (!warnings.isEmpty())
        message += QObject::tr("; %n path(s) kept only up to an error: %1", nullptr, static_cast<int>(warnings.size()))
                       .arg(warnings.join("; "));
      status(message);
    });
  });
  QObject::connect(dock, &CurveLibraryDock::importLibraryRequested, dock, [=](const QString& path) {
    guard(QObject::tr("Import Library"), [&] {
      const int first = doc->library().size();
      const QStringList names = doc->importLibraryFile(path);
      select(first);
      status(QObject::tr("Imported %1 curve(s) from %2").arg(names.size()).arg(QFileInfo(path).fileName()));
    });
  });
  QObject::connect(dock, &CurveLibraryDock::exportSvgRequested, dock, [=](int i, const QString& path) {
    guard(QObject::tr("Export SVG"), [&] {
      doc->exportCurveSvg(i, path);
      status(QObject::tr("Wrote %1").arg(path));
    });
  });
  QObject::connect(dock, &CurveLibraryDock::exportLibraryRequested, dock, [=](const QString& path) {
    guard(QObject::tr("Export Library"), [&] {
      doc->exportLibraryFile(path);
      status(QObject::tr("Wrote %1").arg(path));
    });
  });

  QObject::connect(doc, &commands::Document::libraryChanged, dock, [dock, doc](int i) {
    dock->updateCurve(i, doc->library().curves.at(static_cast<std::size_t>(i)));
  });
  QObject::connect(doc, &commands::Document::libraryReset, dock, [dock, doc] { dock->setLibrary(doc->library()); });
  QObject::connect(doc, &commands::Document::documentReset, dock, [dock, doc] { dock->setLibrary(doc->library()); });
  dock->setLibrary(doc->library());
}

}  // namespace cw::app
