#include "commands/autosave.h"

#include "commands/document.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>

namespace cw::commands {

Autosave::Autosave(Document& doc, QString folder, int intervalMs, QObject* parent)
    : QObject(parent), doc_(doc), folder_(std::move(folder)) {
  timer_.setInterval(intervalMs);
  connect(&timer_, &QTimer::timeout, this, [this] { saveNow(); });
  timer_.start();
}

void Autosave::setInterval(int intervalMs) { timer_.setInterval(intervalMs); }

QString Autosave::recoveryFile() const { return QDir(folder_).filePath("recovery.cwk"); }

bool Autosave::recoveryAvailable() const { return QFile::exists(recoveryFile()); }

QString Autosave::recoveredOriginalPath() const {
  QFile f(QDir(folder_).filePath("recovery.json"));
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object().value("original_path").toString();
}

bool Autosave::saveNow() {
  if (!doc_.isModified()) return false;
  try {
    QDir().mkpath(folder_);
    doc_.prepareToWrite();
    core::saveProject(doc_.project(), recoveryFile().toStdString());
    const QJsonObject meta{{"original_path", doc_.filePath()},
                           {"saved_at", QDateTime::currentDateTimeUtc().toString(Qt::ISODate)}};
    core::writeFileAtomically(QDir(folder_).filePath("recovery.json").toStdString(),
                              QJsonDocument(meta).toJson().toStdString());
  } catch (const core::InputError& e) {
    emit autosaveFailed(QString::fromUtf8(e.what()));
    return false;
  }
  emit autosaved(recoveryFile());
  return true;
}

void Autosave::discard() {
  QFile::remove(recoveryFile());
  QFile::remove(QDir(folder_).filePath("recovery.json"));
}

QString Autosave::defaultFolder() {
  const QByteArray env = qgetenv("CURVEWORK_RECOVERY_DIR");
  if (!env.isEmpty()) return QString::fromLocal8Bit(env);
  return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

}  // namespace cw::commands
