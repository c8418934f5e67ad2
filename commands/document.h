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

  // File operations: not undoable; they reset or mark the undo stack's clean state.
  void newDocument();
  void open(const QString& path);
  void save(const QString& path);
  /** Loads a recovery file's content as an unsaved change of `originalPath` (may be empty). */
  void restoreFromRecovery(const QString& recoveryPath, const QString& originalPath);

  // Mutators for commands only (called from redo()/undo()); each emits its narrow signal.
  void replaceMesh(const core::ControlMesh& mesh, const std::string& source);
  void replaceParameters(const core::ProjectParameters& parameters);

signals:
  void meshChanged();
  void parametersChanged();
  /** The whole project was replaced (new, open, restore): views rebuild everything. */
  void documentReset();
  void filePathChanged(const QString& path);
  void modifiedChanged(bool modified);

private:
  void setFilePath(const QString& path);
  void resetTo(core::Project project, const QString& path, bool dirty);

  core::Project project_;
  QUndoStack undo_;
  QString filePath_;
  bool dirtyWithoutUndo_ = false;  ///< set by restore-from-recovery: changes that are not on the stack
};

}  // namespace cw::commands
