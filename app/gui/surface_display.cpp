#include "app/gui/surface_display.h"

#include "commands/document.h"
#include "core/surface/limit_surface.h"
#include "views/surface_view.h"

#include <QStatusBar>
#include <algorithm>
#include <exception>

namespace cw::app {

namespace {

bool tessellationsBuilt(const core::LimitSurface& surface, int level) {
  for (int l : views::SurfaceView::drawnLevels(level))
    if (!surface.hasSharedTessellation(l)) return false;
  return true;
}

}  // namespace

SurfaceDisplay::SurfaceDisplay(commands::Document& doc, views::SurfaceView& view, QStatusBar& status, QObject* parent)
    : QObject(parent), doc_(doc), view_(view), status_(status) {
  pool_.setMaxThreadCount(1);
  connect(&doc_, &commands::Document::sizingChanged, this, &SurfaceDisplay::showSizing);
}

void SurfaceDisplay::setSizingShown(bool shown) {
  sizingShown_ = shown;
  showSizing();
}

void SurfaceDisplay::setRegion(const std::vector<char>& region) {
  region_.assign(region.begin(), region.end());
  showSizing();
}

void SurfaceDisplay::showSizing() {
  if (!region_.empty() && region_.size() == static_cast<std::size_t>(doc_.mesh().vertexCount())) {
    view_.setSurfaceField(region_, 0, 1, tr("region"));
    return;
  }
  const std::vector<double>& s = doc_.sizing();
  if (!sizingShown_ || s.empty()) {
    view_.setSurfaceField({}, 0, 1, {});
    return;
  }
  auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  double a = *lo, b = *hi;
  if (!(b > a)) a *= 0.9, b *= 1.1;  // one size everywhere: a range around it
  view_.setSurfaceField(s, a, b, tr("size"));
}

SurfaceDisplay::~SurfaceDisplay() { pool_.waitForDone(); }

void SurfaceDisplay::refresh() {
  auto surface = doc_.surface();
  const int level = doc_.project().parameters.displaySubdivisionLevel;
  if (surface && !view_.shows(surface.get(), level) && !tessellationsBuilt(*surface, level)) {
    prepareInBackground(std::move(surface), level);
    return;
  }
  view_.setSurface(std::move(surface), level);
}

void SurfaceDisplay::prepareInBackground(std::shared_ptr<const core::LimitSurface> surface, int level) {
  if (pendingSurface_ == surface.get() && pendingLevel_ == level) return;  // on its way
  pendingSurface_ = surface.get();
  pendingLevel_ = level;
  status_.showMessage(tr("Building the surface at display level %1...").arg(level));
  pool_.start([this, surface = std::move(surface), level] {
    std::shared_ptr<const views::SurfaceDrawing> drawing;
    QString error;
    try {
      drawing = views::SurfaceView::prepareSurface(*surface, level);
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    }
    QMetaObject::invokeMethod(this, [this, surface, level, drawing, error] { adopt(surface, level, drawing, error); },
                              Qt::QueuedConnection);
  });
}

void SurfaceDisplay::adopt(const std::shared_ptr<const core::LimitSurface>& surface, int level,
                           const std::shared_ptr<const views::SurfaceDrawing>& drawing, const QString& error) {
  if (pendingSurface_ == surface.get() && pendingLevel_ == level) {
    pendingSurface_ = nullptr;
    pendingLevel_ = -1;
  }
  if (!drawing) {
    status_.showMessage(tr("The surface could not be built at display level %1: %2").arg(level).arg(error), 10000);
    return;
  }
  status_.clearMessage();
  // The document may have moved on while the worker ran: then show what it holds now.
  if (doc_.surface() != surface || doc_.project().parameters.displaySubdivisionLevel != level) {
    refresh();
    return;
  }
  view_.setSurface(surface, level, drawing);
  showSizing();
  emit shown();
}

}  // namespace cw::app
