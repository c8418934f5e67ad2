#pragma once
#include "core/project/project.h"

#include <QObject>
#include <QString>
#include <QUndoStack>

namespace cw::commands {

/** Owns everything a project holds and the undo stack that changes it. Views read it through
 *  const accessors and narrow signals; every change a user makes goes through a command.
 *  Throwing operations (open, save, import) leave the document unchanged when they fail. */
class Document : public QObject {
  Q_OBJECT
public:
  explicit Document(QObject* parent = nullptr);

  const core::Project& project() const { return project_; }
  const core::ControlMesh& mesh() const { return project_.mesh; }
  const core::CurveLibrary& library() const { return project_.library; }
  QUndoStack* undoStack() { return &undo_; }
  QString filePath() const { return filePath_; }
  /** File name for the title bar: the file's name, or "Untitled". */
  QString displayName() const;
  bool isModified() const { return !undo_.isClean() || dirtyWithoutUndo_; }

  // Undoable edits. Each throws core::InputError before changing anything if its input is bad.
  /** Reads a mesh file and replaces the control mesh, as one undo step. Returns the notes
   *  (triangulation, welding) for the status bar. */
  QStringList importMesh(const QString& path);
  void setParameters(const core::ProjectParameters& parameters);

  // Curve library edits (document_library.cpp). Curve and point indices are checked; a bad one,
  // a non-finite point, an empty or taken name or an out-of-range sample count throws
  // core::InputError and changes nothing.
  /** Inserts a curve (at the end when `index` is -1), its name made unique. Returns its index. */
  int addLibraryCurve(core::LibraryCurve curve, int index = -1);
  /** Adds a built-in curve (core::presetNames()) after the others. Returns its index. */
  int addPresetCurve(const QString& presetName);
  /** Inserts a copy named "<name> copy" right after the curve. Returns the copy's index. */
  int duplicateLibraryCurve(int index);
  void renameLibraryCurve(int index, const QString& name);
  void deleteLibraryCurve(int index);
  /** Moves a curve to position `to` of the library's order. */
  void moveLibraryCurve(int from, int to);
  /** Appends a control point after the last one. */
  void addControlPoint(int curve, const Eigen::Vector2d& position);
  /** Inserts a control point so that it gets index `index`. */
  void insertControlPoint(int curve, int index, const Eigen::Vector2d& position);
  /** Moves a control point; calls with the same drag serial (one mouse drag) are one undo step. */
  void moveControlPoint(int curve, int index, const Eigen::Vector2d& position, int dragSerial);
  void deleteControlPoint(int curve, int index);
  void setCurveClosed(int curve, bool closed);
  void setCurveSplineType(int curve, core::SplineType type);
  void setCurveSampleCount(int curve, int count);
  /** Imports every path of an SVG file as curves, all or nothing, as one undo step. Returns the
   *  new curves' names. */
  QStringList importSvgCurves(const QString& path);
  /** Appends the curves of a .cwlib file, as one undo step. Returns their names. */
  QStringList importLibraryFile(const QString& path);
  /** Writes the library as a .cwlib file (atomically); not an edit. */
  void exportLibraryFile(const QString& path) const;
  /** Writes one curve as SVG; not an edit. */
  void exportCurveSvg(int curve, const QString& path) const;

  // File operations: not undoable; they reset or mark the undo stack's clean state.
  void newDocument();
  void open(const QString& path);
  void save(const QString& path);
  /** Loads a recovery file's content as an unsaved change of `originalPath` (may be empty). */
  void restoreFromRecovery(const QString& recoveryPath, const QString& originalPath);

  // Mutators for commands only (called from redo()/undo()); each emits its narrow signal.
  void replaceMesh(const core::ControlMesh& mesh, const std::string& source);
  void replaceParameters(const core::ProjectParameters& parameters);
  void replaceLibraryCurve(int index, const core::LibraryCurve& curve);
  void insertLibraryCurves(int index, const std::vector<core::LibraryCurve>& curves);
  void removeLibraryCurves(int index, int count);
  void moveLibraryCurveTo(int from, int to);

signals:
  void meshChanged();
  void parametersChanged();
  /** One library curve's content changed (points, flags, name); the list is the same. */
  void libraryChanged(int curveIndex);
  /** Library curves were added, removed or reordered: views reload the whole library. */
  void libraryReset();
  /** The whole project was replaced (new, open, restore): views rebuild everything. */
  void documentReset();
  void filePathChanged(const QString& path);
  void modifiedChanged(bool modified);

private:
  void setFilePath(const QString& path);
  const core::LibraryCurve& checkedCurve(int index) const;
  void resetTo(core::Project project, const QString& path, bool dirty);

  core::Project project_;
  QUndoStack undo_;
  QString filePath_;
  bool dirtyWithoutUndo_ = false;  ///< set by restore-from-recovery: changes that are not on the stack
};

}  // namespace cw::commands
