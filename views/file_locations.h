#pragma once
#include <QDir>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>
#include <QString>

namespace cw::views {

/** Where a file dialog opens: the folder of the file last chosen in any of them, else the
 *  designer's documents folder (never the working directory, which is the build folder when
 *  started from a shell there). */
inline QString dialogDirectory() {
  const QString last = QSettings().value(QStringLiteral("paths/lastDirectory")).toString();
  if (!last.isEmpty() && QDir(last).exists()) return last;
  const QString documents = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
  return !documents.isEmpty() && QDir(documents).exists() ? documents : QDir::homePath();
}

/** A default file name for a save dialog, in dialogDirectory(). */
inline QString inDialogDirectory(const QString& fileName) { return QDir(dialogDirectory()).filePath(fileName); }

/** Remembers the folder of a file chosen in a dialog (nothing when the dialog was cancelled). */
inline void rememberDialogChoice(const QString& chosen) {
  if (!chosen.isEmpty()) QSettings().setValue(QStringLiteral("paths/lastDirectory"), QFileInfo(chosen).absolutePath());
}

}  // namespace cw::views
