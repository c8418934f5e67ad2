#pragma once
#include <QObject>
#include <QString>
#include <QTimer>

namespace cw::commands {

class Document;

/** Writes the document to a recovery file every `interval` while it has unsaved changes, so a
 *  crash loses at most one interval of work. A clean exit calls discard(); a recovery file
 *  found at start-up therefore means the last session did not end cleanly. */
class Autosave : public QObject {
  Q_OBJECT
public:
  /** `folder` holds recovery.cwk and recovery.json (which file it belonged to, when). */
  Autosave(Document& doc, QString folder, int intervalMs, QObject* parent = nullptr);

  void setInterval(int intervalMs);
  int interval() const { return timer_.interval(); }
  QString recoveryFile() const;

  /** True when a previous session left a recovery file behind. */
  bool recoveryAvailable() const;
  /** The file the recovered work belonged to (empty for an untitled document). */
  QString recoveredOriginalPath() const;
  /** Saves now if there are unsaved changes; returns whether a file was written. */
  bool saveNow();
  /** Removes the recovery files (clean exit, or the user declined to restore). */
  void discard();

  /** Default folder: the platform's app-data location, or $CURVEWORK_RECOVERY_DIR. */
  static QString defaultFolder();

signals:
  void autosaved(const QString& path);
  void autosaveFailed(const QString& reason);

private:
  Document& doc_;
  QString folder_;
  QTimer timer_;
};

}  // namespace cw::commands
