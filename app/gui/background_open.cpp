#include "app/gui/background_open.h"

#include "core/surface/limit_surface.h"

#include <QEventLoop>
#include <QFileInfo>
#include <QProgressDialog>
#include <QTimer>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace cw::app {
namespace {

/** How often the event loop looks whether the worker is done. */
constexpr int kPollMs = 15;
/** A busy dialog only for an open that takes longer than this. */
constexpr int kBusyDialogDelayMs = 400;

/** Shared by the worker and the window; the worker touches no Qt object. */
struct OpenState {
  std::mutex mutex;
  std::optional<OpenedProject> result;
  QString error;
  std::atomic<bool> done{false};
};

void readAndBuild(const std::shared_ptr<OpenState>& state, const std::string& path) {
  OpenedProject opened;
  QString error;
  try {
    opened.project = core::loadProject(path);
    if (!opened.project.mesh.empty()) opened.surface = std::make_shared<const core::LimitSurface>(opened.project.mesh);
  } catch (const std::bad_alloc&) {
    error = QObject::tr("out of memory while opening the project");
  } catch (const std::exception& e) {  // InputError, or anything a reader let through
    error = QString::fromUtf8(e.what());
  }
  std::lock_guard lock(state->mutex);
  if (error.isEmpty()) state->result = std::move(opened);
  else state->error = error;
  state->done = true;
}

}  // namespace

std::optional<OpenedProject> openInBackground(QWidget* parent, const QString& path, QString* error) {
  auto state = std::make_shared<OpenState>();
  // Detached: a cancelled open finishes on its own and drops its result with the state.
  std::thread(readAndBuild, state, path.toStdString()).detach();
  QEventLoop loop;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
    if (state->done) loop.quit();
  });
  poll.start(kPollMs);
  QProgressDialog busy(QObject::tr("Opening %1 and building its smooth surface...").arg(QFileInfo(path).fileName()),
                       QObject::tr("Cancel"), 0, 0, parent);
  busy.setObjectName("openProgress");
  busy.setWindowModality(Qt::WindowModal);
  busy.setMinimumDuration(kBusyDialogDelayMs);
  bool cancelled = false;
  QObject::connect(&busy, &QProgressDialog::canceled, &loop, [&] {
    cancelled = true;
    loop.quit();
  });
  if (!state->done) loop.exec();
  if (cancelled && !state->done) {
    if (error) *error = QObject::tr("opening %1 was cancelled").arg(QFileInfo(path).fileName());
    return std::nullopt;
  }
  std::lock_guard lock(state->mutex);
  if (!state->result && error) *error = state->error;
  return std::move(state->result);
}

}  // namespace cw::app
