// The Slice Analogies mode: settings, the region brush, and the pipeline on a worker.
#include "plugins/slicing/slice_analogy_mode.h"

#include "commands/document.h"
#include "core/analogy/library_analogy.h"
#include "core/solver/network_transfer.h"
#include "core/solver/work_pool.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "plugins/slicing/slice_analogy_panel.h"

#include <chrono>

namespace cw::plugins {
namespace {

/** The region brush's default radius as a share of the surface's bounding-box diagonal. */
constexpr double kDefaultBrushShare = 0.08;

Eigen::Vector3d axisVector(int axis) { return Eigen::Vector3d::Unit(std::clamp(axis, 0, 2)); }

}  // namespace

/** One run of the pipeline: what it was given, and what it made. */
struct SliceAnalogyMode::Job {
  std::atomic<bool> cancelled{false};
  core::ControlMesh mesh;
  core::Polyline2 a, aPrime;
  core::SliceAnalogyOptions options;
  core::Network network{0};
  std::shared_ptr<const core::LimitSurface> from;
  Settings settings;
  core::LibraryCurve exampleA, exampleAPrime;
  std::shared_ptr<const Outcome> outcome;
  QString error;
};

/** A finished preview: the reshaped mesh, its limit surface and the network moved onto it. */
struct SliceAnalogyMode::Outcome {
  core::SliceAnalogyResult result;
  std::shared_ptr<const core::LimitSurface> surface, from;
  core::Network network{0}, networkBefore{0};
  Settings settings;
  std::vector<char> region;
  core::LibraryCurve exampleA, exampleAPrime;  ///< as they were when it ran
  double seconds = 0;
};

SliceAnalogyMode::SliceAnalogyMode() { pool_.setMaxThreadCount(1); }

SliceAnalogyMode::~SliceAnalogyMode() {
  if (job_) job_->cancelled = true;
  pool_.waitForDone();
}

void SliceAnalogyMode::activate(ModeContext& context) {
  context_ = &context;
  commands::Document* doc = context.document;
  auto surfaceGone = [this] {
    painting_ = false;  // a stroke in progress was on the mesh that went
    invalidate();
    if (!document()) return;
    if (!region_.empty()) {  // painted on the mesh that goes: kept for it, in case it comes back
      savedRegion_ = region_;
      region_.clear();
    } else if (!savedRegion_.empty() && document()->mesh() == regionMesh_) {
      region_ = savedRegion_;
    }
    showRegion();
    emit stateChanged();
  };
  connections_.push_back(connect(doc, &commands::Document::meshChanged, this, surfaceGone));
  connections_.push_back(connect(doc, &commands::Document::documentReset, this, surfaceGone));
  connections_.push_back(connect(doc, &commands::Document::libraryReset, this, [this] {
    invalidate();
    emit stateChanged();
  }));
  connections_.push_back(connect(doc, &commands::Document::libraryChanged, this, [this](int curve) {
    if (curve == settings_.exampleA || curve == settings_.exampleAPrime) invalidate();
  }));
  connections_.push_back(connect(doc, &commands::Document::networkChanged, this, [this] { invalidate(); }));
  showRegion();
  showPreview();
  emit stateChanged();
}

void SliceAnalogyMode::deactivate() {
  cancel();
  for (auto& c : connections_) disconnect(c);
  connections_.clear();
  if (context_ && context_->setSliceCurves) context_->setSliceCurves({}, {});
  if (context_ && context_->showRegion) context_->showRegion({});
  context_ = nullptr;
}

QWidget* SliceAnalogyMode::panel() {
  if (!panel_) panel_ = new SliceAnalogyPanel(*this);
  return panel_;
}

void SliceAnalogyMode::status(const QString& s) const {
  if (context_ && context_->showStatus) context_->showStatus(s);
}

void SliceAnalogyMode::setSettings(const Settings& s) {
  if (s == settings_) return;
  settings_ = s;
  invalidate();
  emit stateChanged();
}

void SliceAnalogyMode::invalidate() {
  if (job_) cancel();
  clearPreview();
}

core::SliceAnalogyOptions SliceAnalogyMode::options() const {
  core::SliceAnalogyOptions o;
  for (const Family& f : {settings_.first, settings_.second}) {
    if (!f.enabled) continue;
    core::SliceFamily family;
    family.kind = f.kind;
    family.direction = axisVector(f.axis);
    family.count = f.count;
    o.families.push_back(family);
  }
  o.level = settings_.level;
  o.exampleLength = settings_.exampleLength;
  o.radius = settings_.radius;
  o.analogy.keepNormalSide = settings_.keepSide;
  o.region = region_;
  o.threads = core::WorkPool::hardwareThreads();
  return o;
}

void SliceAnalogyMode::addShippedExample(const QString& name) {
  if (!document()) return;
  try {
    const int a = document()->addAnalogyExample(name);
    settings_.exampleA = a;
    settings_.exampleAPrime = a + 1;
    invalidate();
  } catch (const core::InputError& e) {
    status(tr("Slice Analogies: %1").arg(QString::fromUtf8(e.what())));
  }
  emit stateChanged();
}

const core::CurveLibrary* SliceAnalogyMode::library() const { return document() ? &document()->library() : nullptr; }

// --- the region brush --------------------------------------------------------------------------

bool SliceAnalogyMode::press(const ViewEvent& e) {
  if (tool_ == RegionTool::None || e.button != Qt::LeftButton || !e.hit || !document()) return false;
  if (e.modifiers & (Qt::AltModifier | Qt::ControlModifier)) return false;  // the camera's
  const core::ControlMesh& mesh = document()->mesh();
  if (mesh.empty()) return false;
  if (!(brushRadius_ > 0)) brushRadius_ = kDefaultBrushShare * document()->surface()->scale();
  // The first stroke of Paint starts from nothing painted; of Erase, from everything.
  if (region_.size() != static_cast<std::size_t>(mesh.vertexCount()))
    region_.assign(static_cast<std::size_t>(mesh.vertexCount()), tool_ == RegionTool::Erase ? 1 : 0);
  painting_ = true;
  regionMesh_ = mesh;
  paintAt(e.position);
  return true;
}

bool SliceAnalogyMode::drag(const ViewEvent& e) {
  if (!painting_) return false;
  if (e.hit) paintAt(e.position);
  return true;
}

bool SliceAnalogyMode::release(const ViewEvent&) {
  if (!painting_) return false;
  painting_ = false;
  const auto inside = std::count(region_.begin(), region_.end(), 1);
  status(tr("Region: %1 of %2 control vertices").arg(inside).arg(region_.size()));
  emit stateChanged();
  return true;
}

void SliceAnalogyMode::paintAt(const Eigen::Vector3d& at) {
  const core::ControlMesh& mesh = document()->mesh();
  if (region_.size() != static_cast<std::size_t>(mesh.vertexCount())) return;  // the mesh changed under the stroke
  const char value = tool_ == RegionTool::Paint ? 1 : 0;
  for (int v = 0; v < mesh.vertexCount(); ++v)
    if ((Eigen::Vector3d(mesh.vertices.row(v)) - at).norm() <= brushRadius_) region_[static_cast<std::size_t>(v)] = value;
  invalidate();
  showRegion();
}

void SliceAnalogyMode::clearRegion() {
  region_.clear();
  savedRegion_.clear();
  invalidate();
  showRegion();
  emit stateChanged();
}

void SliceAnalogyMode::showRegion() const {
  if (context_ && context_->showRegion) context_->showRegion(region_);
}

// --- the pipeline ------------------------------------------------------------------------------

bool SliceAnalogyMode::preview() {
  commands::Document* doc = document();
  if (!doc || doc->mesh().empty()) return status(tr("Slice Analogies need a surface: open or import a mesh")), false;
  const core::CurveLibrary& lib = doc->library();
  const auto known = [&](int i) { return i >= 0 && i < lib.size(); };
  if (!known(settings_.exampleA) || !known(settings_.exampleAPrime))
    return status(tr("Choose the example pair A and A' from the curve library")), false;
  auto job = std::make_shared<Job>();
  try {
    std::tie(job->a, job->aPrime) = core::examplePolylines(lib.curves[static_cast<std::size_t>(settings_.exampleA)],
                                                           lib.curves[static_cast<std::size_t>(settings_.exampleAPrime)]);
    job->options = options();
    core::checkSliceAnalogy(doc->mesh(), job->a, job->aPrime, job->options);
  } catch (const core::InputError& e) {
    status(tr("Slice Analogies: %1").arg(QString::fromUtf8(e.what())));
    return false;
  }
  cancel();
  job->mesh = doc->mesh();
  job->network = doc->network();
  job->from = doc->surface();
  job->settings = settings_;
  job->exampleA = lib.curves[static_cast<std::size_t>(settings_.exampleA)];
  job->exampleAPrime = lib.curves[static_cast<std::size_t>(settings_.exampleAPrime)];
  job_ = job;
  pool_.start([this, job] {
    const auto start = std::chrono::steady_clock::now();
    try {
      auto out = std::make_shared<Outcome>();
      out->result = core::applySliceAnalogy(job->mesh, job->a, job->aPrime, job->options, [this, job](double f) {
        QMetaObject::invokeMethod(this, [this, job, f] {
          if (job == job_) emit progressed(f);  // not a cancelled run's
        }, Qt::QueuedConnection);
        return !job->cancelled.load();
      });
      if (!out->result.cancelled && !job->cancelled) {
        out->surface = std::make_shared<const core::LimitSurface>(out->result.deformed);
        out->network = job->network.curveCount() > 0 ? core::transferNetwork(job->network, *job->from, *out->surface)
                                                      : core::Network(out->result.deformed.faceCount());
        out->networkBefore = job->network;
        out->from = job->from;
        out->settings = job->settings;
        out->region = job->options.region;
        out->exampleA = job->exampleA;
        out->exampleAPrime = job->exampleAPrime;
        out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        job->outcome = out;
      }
    } catch (const std::exception& e) {
      job->error = QString::fromUtf8(e.what());
    }
    QMetaObject::invokeMethod(this, [this, job] { finish(job); }, Qt::QueuedConnection);
  });
  emit stateChanged();
  return true;
}

void SliceAnalogyMode::finish(std::shared_ptr<Job> job) {
  if (job != job_) return;  // cancelled and superseded
  job_.reset();
  const bool wanted = applyWhenDone_;
  applyWhenDone_ = false;
  if (!job->error.isEmpty()) {
    summary_ = tr("Not done: %1").arg(job->error);
    status(tr("Slice Analogies: %1").arg(job->error));
  } else if (!job->outcome) {
    summary_ = tr("Cancelled");
  } else {
    outcome_ = job->outcome;
    const core::SliceAnalogyResult& r = outcome_->result;
    summary_ = tr("%1 slices (%2 too short), %3 of %4 vertices moved, at most %5; %6 s")
                   .arg(r.slices).arg(r.skipped).arg(r.moved).arg(r.deformed.vertexCount())
                   .arg(r.largestMove, 0, 'g', 3).arg(outcome_->seconds, 0, 'f', 2);
    showPreview();
    if (wanted) commit();
  }
  emit stateChanged();
}

bool SliceAnalogyMode::outcomeIsCurrent() const {
  const commands::Document* doc = document();
  if (!doc || !outcome_) return false;
  const core::CurveLibrary& lib = doc->library();
  const auto same = [&](int i, const core::LibraryCurve& c) { return i >= 0 && i < lib.size() && lib.curves[static_cast<std::size_t>(i)] == c; };
  return outcome_->from == doc->surface() && outcome_->networkBefore == doc->network() && outcome_->region == region_ &&
         outcome_->settings == settings_ && same(settings_.exampleA, outcome_->exampleA) &&
         same(settings_.exampleAPrime, outcome_->exampleAPrime);
}

bool SliceAnalogyMode::apply() {
  if (!document()) return false;
  if (outcomeIsCurrent()) {
    commit();
    return true;
  }
  clearPreview();
  if (!preview()) return false;
  applyWhenDone_ = true;
  return true;
}

void SliceAnalogyMode::commit() {
  const std::shared_ptr<const Outcome> out = outcome_;
  if (!outcomeIsCurrent()) {  // the document or the settings moved on while it ran
    status(tr("Slice Analogies: the preview is out of date; preview again"));
    clearPreview();
    emit stateChanged();
    return;
  }
  try {
    document()->reshapeSurface(out->result.deformed, out->surface, out->network, tr("Slice Analogy"));
    status(tr("Surface reshaped: %1 vertices, %2 moved").arg(out->result.deformed.vertexCount()).arg(out->result.moved));
  } catch (const std::exception& e) {
    status(tr("Slice Analogies: %1").arg(QString::fromUtf8(e.what())));
  }
  clearPreview();
  emit stateChanged();
}

void SliceAnalogyMode::cancel() {
  if (job_) job_->cancelled = true;
  job_.reset();
  applyWhenDone_ = false;
  emit stateChanged();
}

void SliceAnalogyMode::clearPreview() {
  if (!outcome_) return;
  outcome_.reset();
  showPreview();
}

void SliceAnalogyMode::showPreview() const {
  if (!context_ || !context_->setSliceCurves) return;
  std::vector<std::vector<Eigen::Vector3d>> before, after;
  if (outcome_)
    for (const core::SliceCurve& c : outcome_->result.curves) {
      before.push_back(c.before);
      after.push_back(c.after);
    }
  context_->setSliceCurves(before, after);
}

}  // namespace cw::plugins
