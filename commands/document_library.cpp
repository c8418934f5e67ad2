// The Document's curve library edits: check the request, then push one command.
#include "commands/document.h"
#include "commands/library_commands.h"
#include "core/analogy/library_analogy.h"
#include "core/library/presets.h"
#include "core/library/svg_io.h"
#include "core/util/input_error.h"

#include <QFileInfo>

namespace cw::commands {
namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

void checkPoint(const Eigen::Vector2d& p) {
  if (!p.allFinite()) throw core::InputError("a control point must have finite coordinates");
}

}  // namespace

const core::LibraryCurve& Document::checkedCurve(int index) const {
  if (index < 0 || index >= project_.library.size())
    throw core::InputError("there is no library curve " + std::to_string(index) + " (the library has " +
                           std::to_string(project_.library.size()) + ")");
  return project_.library.curves[static_cast<std::size_t>(index)];
}

int Document::addLibraryCurve(core::LibraryCurve curve, int index) {
  if (index == -1) index = project_.library.size();
  if (index < 0 || index > project_.library.size())
    throw core::InputError("cannot insert a curve at position " + std::to_string(index));
  if (curve.name.empty()) curve.name = "Curve";
  curve.name = project_.library.uniqueName(curve.name);
  core::validateCurve(curve);
  const QString text = tr("Add Curve %1").arg(qs(curve.name));
  undo_.push(new InsertLibraryCurvesCommand(*this, index, {std::move(curve)}, text));
  return index;
}

int Document::addPresetCurve(const QString& presetName) {
  return addLibraryCurve(core::makePreset(presetName.toStdString()));
}

int Document::addAnalogyExample(const QString& name) {
  auto [a, aPrime] = core::makeAnalogyExample(name.toStdString());
  core::CurveLibrary names = project_.library;
  for (core::LibraryCurve* c : {&a, &aPrime}) {
    c->name = names.uniqueName(c->name);
    names.curves.push_back(*c);
  }
  const int at = project_.library.size();
  undo_.push(new InsertLibraryCurvesCommand(*this, at, {a, aPrime}, tr("Add Example Pair %1").arg(name)));
  return at;
}

int Document::addAnalogyCurve(int a, int aPrime, int b, const core::AnalogyOptions& options) {
  core::LibraryCurve result = core::analogyOfCurve(checkedCurve(a), checkedCurve(aPrime), checkedCurve(b), options);
  return addLibraryCurve(std::move(result));
}

int Document::duplicateLibraryCurve(int index) {
  core::LibraryCurve copy = checkedCurve(index);
  copy.name = copy.name + " copy";
  return addLibraryCurve(std::move(copy), index + 1);
}

void Document::renameLibraryCurve(int index, const QString& name) {
  const core::LibraryCurve& before = checkedCurve(index);
  const std::string n = name.trimmed().toStdString();
  if (n.empty()) throw core::InputError("a library curve needs a name");
  if (n == before.name) return;
  for (const auto& c : project_.library.curves)
    if (c.name == n) throw core::InputError("there is already a curve named '" + n + "'");
  core::LibraryCurve after = before;
  after.name = n;
  undo_.push(new EditLibraryCurveCommand(*this, index, before, after,
                                         tr("Rename Curve %1 to %2").arg(qs(before.name), qs(n))));
}

void Document::deleteLibraryCurve(int index) {
  undo_.push(new DeleteLibraryCurveCommand(*this, index, checkedCurve(index)));
}

void Document::moveLibraryCurve(int from, int to) {
  const core::LibraryCurve& c = checkedCurve(from);
  checkedCurve(to);
  if (from == to) return;
  undo_.push(new MoveLibraryCurveCommand(*this, from, to, qs(c.name)));
}

void Document::addControlPoint(int curve, const Eigen::Vector2d& position) {
  insertControlPoint(curve, static_cast<int>(checkedCurve(curve).controlPoints.size()), position);
}

void Document::insertControlPoint(int curve, int index, const Eigen::Vector2d& position) {
  const core::LibraryCurve& before = checkedCurve(curve);
  checkPoint(position);
  if (index < 0 || index > static_cast<int>(before.controlPoints.size()))
    throw core::InputError("cannot insert a control point at position " + std::to_string(index) + " of curve '" +
                           before.name + "'");
  core::LibraryCurve after = before;
  after.controlPoints.insert(after.controlPoints.begin() + index, position);
  undo_.push(new EditLibraryCurveCommand(*this, curve, before, after, tr("Add Point to %1").arg(qs(before.name))));
}

void Document::moveControlPoint(int curve, int index, const Eigen::Vector2d& position, int dragSerial) {
  const core::LibraryCurve& before = checkedCurve(curve);
  checkPoint(position);
  if (index < 0 || index >= static_cast<int>(before.controlPoints.size()))
    throw core::InputError("curve '" + before.name + "' has no control point " + std::to_string(index));
  if (before.controlPoints[static_cast<std::size_t>(index)] == position) return;
  core::LibraryCurve after = before;
  after.controlPoints[static_cast<std::size_t>(index)] = position;
  undo_.push(new MoveControlPointCommand(*this, curve, index, dragSerial, before, after));
}

void Document::deleteControlPoint(int curve, int index) {
  const core::LibraryCurve& before = checkedCurve(curve);
  if (index < 0 || index >= static_cast<int>(before.controlPoints.size()))
    throw core::InputError("curve '" + before.name + "' has no control point " + std::to_string(index));
  core::LibraryCurve after = before;
  after.controlPoints.erase(after.controlPoints.begin() + index);
  undo_.push(
      new EditLibraryCurveCommand(*this, curve, before, after, tr("Delete Point of %1").arg(qs(before.name))));
}

void Document::setCurveClosed(int curve, bool closed) {
  const core::LibraryCurve& before = checkedCurve(curve);
  if (before.closed == closed) return;
  core::LibraryCurve after = before;
  after.closed = closed;
  undo_.push(new EditLibraryCurveCommand(*this, curve, before, after,
                                         (closed ? tr("Close %1") : tr("Open %1")).arg(qs(before.name))));
}

void Document::setCurveSplineType(int curve, core::SplineType type) {
  const core::LibraryCurve& before = checkedCurve(curve);
  if (before.spline == type) return;
  core::LibraryCurve after = before;
  after.spline = type;
  const QString kind = type == core::SplineType::BSpline ? tr("B-spline") : tr("Catmull-Rom");
  undo_.push(new EditLibraryCurveCommand(*this, curve, before, after,
                                         tr("Make %1 a %2").arg(qs(before.name), kind)));
}

void Document::setCurveSampleCount(int curve, int count) {
  const core::LibraryCurve& before = checkedCurve(curve);
  if (before.sampleCount == count) return;
  core::LibraryCurve after = before;
  after.sampleCount = count;
  core::validateCurve(after);  // the range message names the curve
  undo_.push(new EditLibraryCurveCommand(*this, curve, before, after,
                                         tr("Sample %1 with %2 points").arg(qs(before.name)).arg(count)));
}

QStringList Document::importSvgCurves(const QString& path, QStringList* warnings) {
  std::vector<std::string> notes;
  core::SvgImportOptions options;
  options.warnings = &notes;
  std::vector<core::LibraryCurve> curves = core::importSvg(path.toStdString(), options);  // throws: nothing changed
  if (warnings)
    for (const std::string& n : notes) *warnings << qs(n);
  core::CurveLibrary names = project_.library;  // unique against the library and each other
  QStringList added;
  for (auto& c : curves) {
    c.name = names.uniqueName(c.name);
    names.curves.push_back(c);
    added << qs(c.name);
  }
  undo_.push(new InsertLibraryCurvesCommand(*this, project_.library.size(), std::move(curves),
                                            tr("Import %1").arg(QFileInfo(path).fileName())));
  return added;
}

QStringList Document::importLibraryFile(const QString& path) {
  core::CurveLibrary lib = core::loadLibrary(path.toStdString());
  if (lib.empty()) throw core::InputError(QFileInfo(path).fileName().toStdString() + " holds no curves");
  core::CurveLibrary names = project_.library;
  QStringList added;
  for (auto& c : lib.curves) {
    c.name = names.uniqueName(c.name);
    names.curves.push_back(c);
    added << qs(c.name);
  }
  undo_.push(new InsertLibraryCurvesCommand(*this, project_.library.size(), std::move(lib.curves),
                                            tr("Import %1").arg(QFileInfo(path).fileName())));
  return added;
}

void Document::exportLibraryFile(const QString& path) const { core::saveLibrary(project_.library, path.toStdString()); }

void Document::exportCurveSvg(int curve, const QString& path) const {
  core::exportCurveSvg(checkedCurve(curve), path.toStdString());
}

void Document::replaceLibraryCurve(int index, const core::LibraryCurve& curve) {
  project_.library.curves.at(static_cast<std::size_t>(index)) = curve;
  emit libraryChanged(index);
}

void Document::insertLibraryCurves(int index, const std::vector<core::LibraryCurve>& curves) {
  auto& v = project_.library.curves;
  v.insert(v.begin() + index, curves.begin(), curves.end());
  emit libraryReset();
}

void Document::removeLibraryCurves(int index, int count) {
  auto& v = project_.library.curves;
  v.erase(v.begin() + index, v.begin() + index + count);
  emit libraryReset();
}

void Document::moveLibraryCurveTo(int from, int to) {
  auto& v = project_.library.curves;
  core::LibraryCurve c = std::move(v[static_cast<std::size_t>(from)]);
  v.erase(v.begin() + from);
  v.insert(v.begin() + to, std::move(c));
  emit libraryReset();
}

}  // namespace cw::commands
