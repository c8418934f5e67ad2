#include "app/gui/background_open.h"

#include "views/surface_view.h"

#include "core/surface/limit_surface.h"

#include <QEventLoop>
#include <QFileInfo>
#include <QProgressDialog>
#include <QTimer>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace cw::app {
namespace {

/** How often the event loop looks whether the worker is done. */
constexpr int kPollMs = 15;
/** A busy dialog only for work that takes longer than this. */
constexpr int kBusyDialogDelayMs = 400;

/** Shared by the worker and the window; the worker touches no Qt object. */
template <class T>
struct Job {
  std::mutex mutex;
  std::optional<T> result;
  QString error;
  std::atomic<bool> done{false};
};

/** Runs `work` on a detached worker (a cancelled job finishes on its own and drops its result
 *  with the job) while a local event loop runs; false when the designer cancels first. */
template <class T>
std::optional<T> runInBackground(QWidget* parent, const QString& label, std::function<T()> work, QString* error) {
  auto job = std::make_shared<Job<T>>();
  std::thread([job, work = std::move(work)] {
    std::optional<T> result;
    QString why;
    try {
      result = work();
    } catch (const std::bad_alloc&) {
      why = QObject::tr("out of memory");
    } catch (const std::exception& e) {  // InputError, or anything a reader let through
      why = QString::fromUtf8(e.what());
    }
    std::lock_guard lock(job->mutex);
    job->result = std::move(result);
    job->error = why;
    job->done = true;
  }).detach();
  QEventLoop loop;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
    if (job->done) loop.quit();
  });
  poll.start(kPollMs);
  QProgressDialog busy(label, QObject::tr("Cancel"), 0, 0, parent);
  busy.setObjectName("backgroundProgress");
  busy.setWindowModality(Qt::WindowModal);
  busy.setMinimumDuration(kBusyDialogDelayMs);
  bool cancelled = false;
  QObject::connect(&busy, &QProgressDialog::canceled, &loop, [&] {
    cancelled = true;
    loop.quit();
  });
  if (!job->done) loop.exec();
  if (cancelled && !job->done) {
    if (error) error->clear();  // nothing to report: the designer asked for it
    return std::nullopt;
  }
  std::lock_guard lock(job->mutex);
  if (!job->result && error) *error = job->error;
  return std::move(job->result);
}

std::shared_ptr<const core::LimitSurface> surfaceOf(const core::ControlMesh& mesh, int displayLevel) {
  if (mesh.empty()) return nullptr;
  auto surface = std::make_shared<const core::LimitSurface>(mesh);
  // Its search tree and the tessellations the view draws, here on the worker: the view's first
  // pick and its setSurface would build them on the GUI thread.
  (void)surface->closestPoint(Eigen::Vector3d::Zero());
  for (int level : views::SurfaceView::drawnLevels(displayLevel)) (void)surface->sharedTessellation(level);
  return surface;
}

}  // namespace

std::optional<OpenedProject> openInBackground(QWidget* parent, const QString& path, QString* error) {
  const QString label = QObject::tr("Opening %1 and building its smooth surface...").arg(QFileInfo(path).fileName());
  return runInBackground<OpenedProject>(parent, label, [file = path.toStdString()] {
    OpenedProject opened;
    opened.project = core::loadProject(file);
    opened.surface = surfaceOf(opened.project.mesh, opened.project.parameters.displaySubdivisionLevel);
    return opened;
  }, error);
}

std::optional<ImportedMesh> importInBackground(QWidget* parent, const QString& path,
                                               const core::MeshImportOptions& options, int displayLevel,
                                               QString* error) {
  const QString label = QObject::tr("Importing %1 and building its smooth surface...").arg(QFileInfo(path).fileName());
  return runInBackground<ImportedMesh>(parent, label, [file = path.toStdString(), options, displayLevel] {
    ImportedMesh imported;
    imported.result = core::importMesh(file, options);
    imported.surface = surfaceOf(imported.result.mesh, displayLevel);
    return imported;
  }, error);
}

}  // namespace cw::app
