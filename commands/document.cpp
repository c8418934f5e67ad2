#include "commands/document.h"

#include "commands/mesh_commands.h"
#include "core/mesh/mesh_import.h"
#include "core/util/atomic_file.h"

#include <QFileInfo>

namespace cw::commands {

Document::Document(QObject* parent) : QObject(parent) {
  connect(&undo_, &QUndoStack::cleanChanged, this, [this](bool) { emit modifiedChanged(isModified()); });
}

QString Document::displayName() const {
  return filePath_.isEmpty() ? QStringLiteral("Untitled") : QFileInfo(filePath_).fileName();
}

QStringList Document::importMesh(const QString& path) {
  core::MeshImportResult r = core::importMesh(path.toStdString());  // throws: nothing changed
  const std::string source = QFileInfo(path).fileName().toStdString();
  undo_.push(new ImportMeshCommand(*this, project_.mesh, project_.meshSource, std::move(r.mesh), source));
  QStringList notes;
  for (const auto& m : r.notes.messages) notes << QString::fromStdString(m);
  return notes;
}

void Document::setParameters(const core::ProjectParameters& parameters) {
  core::validateParameters(parameters);
  if (parameters == project_.parameters) return;
  undo_.push(new SetParametersCommand(*this, project_.parameters, parameters));
}

void Document::newDocument() { resetTo(core::Project{}, QString(), false); }

void Document::open(const QString& path) {
  core::Project p = core::loadProject(path.toStdString());  // throws: nothing changed
  resetTo(std::move(p), QFileInfo(path).absoluteFilePath(), false);
}

void Document::save(const QString& path) {
  core::saveProject(project_, path.toStdString());  // atomic; throws with the old file intact
  dirtyWithoutUndo_ = false;
  setFilePath(QFileInfo(path).absoluteFilePath());
  undo_.setClean();
  emit modifiedChanged(false);
}

void Document::restoreFromRecovery(const QString& recoveryPath, const QString& originalPath) {
  core::Project p = core::loadProject(recoveryPath.toStdString());
  resetTo(std::move(p), originalPath, true);
}

void Document::replaceMesh(const core::ControlMesh& mesh, const std::string& source) {
  project_.mesh = mesh;
  project_.meshSource = source;
  emit meshChanged();
}

void Document::replaceParameters(const core::ProjectParameters& parameters) {
  project_.parameters = parameters;
  emit parametersChanged();
}

void Document::setFilePath(const QString& path) {
  if (path == filePath_) return;
  filePath_ = path;
  emit filePathChanged(path);
}

void Document::resetTo(core::Project project, const QString& path, bool dirty) {
  undo_.clear();
  project_ = std::move(project);
  dirtyWithoutUndo_ = dirty;
  setFilePath(path);
  emit documentReset();
  emit modifiedChanged(isModified());
}

}  // namespace cw::commands
