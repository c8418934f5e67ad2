// The main window's File menu: new, open, save, import, screenshot, preferences, recent files.
#include "app/gui/main_window.h"

#include "app/gui/analysis_wiring.h"
#include "app/gui/background_open.h"
#include "app/gui/preferences.h"

#include "commands/autosave.h"
#include "commands/document.h"
#include "core/project/starting_project.h"
#include "views/file_locations.h"
#include "views/surface_view.h"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QStatusBar>

namespace cw::app {

namespace {

constexpr int kMaxRecent = 8;

QString meshFilter() {
  return QObject::tr("Meshes (*.obj *.off *.ply *.stl *.OBJ *.OFF *.PLY *.STL)");
}

}  // namespace

void MainWindow::onNew() {
  if (!maybeSave()) return;
  startNewProject();
}

void MainWindow::startNewProject() {
  document_->newDocument(core::startingProject());
  statusBar()->showMessage(tr("New project: import a mesh (Ctrl+I) or open a project (Ctrl+O), then place curves "
                              "from the Curve Library in Manual Layout"));
}

void MainWindow::onOpen() {
  if (!maybeSave()) return;
  const QString path = QFileDialog::getOpenFileName(this, tr("Open"), views::dialogDirectory(),
                                                    tr("Curvework projects (*.cwk);;") + meshFilter());
  if (path.isEmpty()) return;
  views::rememberDialogChoice(path);
  if (QFileInfo(path).suffix().compare("cwk", Qt::CaseInsensitive) != 0) {
    if (importMeshInteractively(path)) rememberRecent(QFileInfo(path).absoluteFilePath());
    return;
  }
  QString error;
  if (!openPath(path, &error) && !error.isEmpty()) showError(tr("Open failed"), error);  // empty: cancelled
}

bool MainWindow::onSave() {
  if (document_->filePath().isEmpty()) return onSaveAs();
  QString error;
  if (savePath(document_->filePath(), &error)) return true;
  showError(tr("Save failed"), error);
  return false;
}

bool MainWindow::onSaveAs() {
  const QString start = !document_->filePath().isEmpty() ? document_->filePath()
                                                          : views::inDialogDirectory(tr("untitled.cwk"));
  QString path = QFileDialog::getSaveFileName(this, tr("Save Project"), start, tr("Curvework projects (*.cwk)"));
  if (path.isEmpty()) return false;
  views::rememberDialogChoice(path);
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".cwk");
  QString error;
  if (savePath(path, &error)) return true;
  showError(tr("Save failed"), error);
  return false;
}

void MainWindow::onImportMesh() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Import Mesh"), views::dialogDirectory(), meshFilter());
  if (path.isEmpty()) return;
  views::rememberDialogChoice(path);
  importMeshInteractively(path);
}

bool MainWindow::importMeshInteractively(const QString& path) {
  QString error;
  if (importMeshPath(path, &error)) return true;
  if (error.isEmpty()) return false;  // cancelled
  // Would a repair fix it? A dry run says what it would change before the designer agrees.
  core::MeshImportOptions options;
  options.repair = true;
  QString repairWould, stillWrong;
  try {
    const core::MeshImportResult trial = core::importMesh(path.toStdString(), options);
    for (const std::string& c : trial.repair.changes()) repairWould += QStringLiteral("\n  - ") + QString::fromStdString(c);
  } catch (const std::exception& e) {
    stillWrong = QString::fromUtf8(e.what());
  }
  if (repairWould.isEmpty()) {
    showError(tr("Import failed"), stillWrong.isEmpty() || stillWrong == error ? error : error + tr("\n(A repair would not fix it: %1)").arg(stillWrong));
    return false;
  }
  QMessageBox box(QMessageBox::Warning, tr("Import failed"), error, QMessageBox::Cancel, this);
  box.setObjectName("repairOffer");
  box.setInformativeText(tr("Curvework can repair the mesh and import it; the repair will change:%1").arg(repairWould));
  QPushButton* repair = box.addButton(tr("Repair and Import"), QMessageBox::AcceptRole);
  repair->setObjectName("repairAndImport");
  box.exec();
  if (box.clickedButton() != repair) return false;
  try {
    QString why;
    std::optional<ImportedMesh> imported =
        importInBackground(this, path, options, document_->project().parameters.displaySubdivisionLevel, &why);
    if (!imported) {
      if (!why.isEmpty()) showError(tr("Import failed"), why);
      return false;
    }
    const QStringList notes =
        document_->importMeshResult(std::move(imported->result), path, std::move(imported->surface), true);
    statusBar()->showMessage(tr("Imported %1, %2").arg(QFileInfo(path).fileName(), notes.join(QStringLiteral("; "))), 15000);
    view_->resetCamera();
    return true;
  } catch (const std::exception& e) {
    showError(tr("Import failed"), QString::fromUtf8(e.what()));
    return false;
  }
}

void MainWindow::onScreenshot() {
  QString path = QFileDialog::getSaveFileName(this, tr("Save Screenshot"),
                                              views::inDialogDirectory(QStringLiteral("curvework.png")),
                                              tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  views::rememberDialogChoice(path);
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".png");
  QString error;
  if (!saveScreenshot(path, &error)) showError(tr("Screenshot failed"), error);
}

void MainWindow::onPreferences() {
  views::PreferencesDialog dialog(this);
  dialog.setPreferences(preferences_);
  if (dialog.exec() != QDialog::Accepted) return;
  applyPreferences(dialog.preferences());
  savePreferences(preferences_);
}

void MainWindow::applyPreferences(const views::Preferences& p) {
  preferences_ = p;
  views::setDisplayedLengthUnit(p.lengthUnit);
  document_->setDefaultRodRadiusMm(p.defaultRodRadiusMm);
  const core::MaterialPreset* material = core::findMaterialPreset(p.defaultMaterial.toStdString());
  analysisWiring_->setDefaultMaterial(material ? *material : core::materialPresets().front());
  autosave_->setInterval(p.autosaveMinutes * 60 * 1000);
}

void MainWindow::rememberRecent(const QString& path) {
  // One entry per file, however it was named (relative, through a link, ...).
  const QFileInfo info(path);
  const QString canonical = info.canonicalFilePath().isEmpty() ? info.absoluteFilePath() : info.canonicalFilePath();
  QSettings settings;
  QStringList recent;
  for (const QString& p : settings.value("recentFiles").toStringList()) {
    const QFileInfo old(p);
    const QString known = old.canonicalFilePath().isEmpty() ? old.absoluteFilePath() : old.canonicalFilePath();
    if (known != canonical && !recent.contains(known)) recent << known;
  }
  recent.prepend(canonical);
  while (recent.size() > kMaxRecent) recent.removeLast();
  settings.setValue("recentFiles", recent);
  refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  const QStringList recent = QSettings().value("recentFiles").toStringList();
  for (const QString& path : recent) {
    // The name first, then where it is: two files of one name stay apart.
    const QString text = QStringLiteral("%1  (%2)").arg(QFileInfo(path).fileName(),
                                                        QDir::toNativeSeparators(QFileInfo(path).absolutePath()));
    recentMenu_->addAction(text, this, [this, path] {
      if (!maybeSave()) return;
      QString error;
      if (!openPath(path, &error) && !error.isEmpty()) showError(tr("Open failed"), error);
    })->setToolTip(path);
  }
  recentMenu_->setEnabled(!recent.isEmpty());
}

}  // namespace cw::app
