#pragma once
#include "core/solver/network.h"
#include "core/solver/pack_shapes.h"
#include "plugins/layout_mode.h"

#include <QObject>
#include <atomic>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

namespace cw::plugins {

class PackingPanel;

/** Deformable packing as a designer's tool (seed paper 000_*, section 4.3): sizes painted on
 *  the surface with a brush, a count or mix of library curves seeded by dart throwing around the
 *  curves already placed (kept in place, locked), then grown by the live solver toward their
 *  targets, with pause and resume; touching curves can then be connected. Seeding, each run of
 *  growth, each brush stroke and the connecting are one undo step each. The seeding and the
 *  growth run on workers; the GUI thread only hands results over. */
class PackingMode : public QObject, public LayoutMode {
  Q_OBJECT
public:
  enum class Brush { None, Paint, Smooth };
  /** One library curve of the mix and its share. */
  struct MixEntry {
    int libraryIndex = 0;
    double weight = 1.0;
  };
  struct Settings {
    int count = 40;
    /** With painted sizes, instead of the count: this share of as many curves as fit (0: the
     *  count). */
    double density = 0;
    double coverage = 1.5;  ///< without a sizing field
    std::uint64_t seed = 1;
    core::PackOrientation orientation = core::PackOrientation::Random;
    bool useSizing = true;  ///< seed and grow to the painted field, when there is one
    std::vector<MixEntry> mix;  ///< empty: circles
    double until = 1e-3;        ///< the stop criterion: relative energy change over 10 steps
    int maxIterations = 1000;
  };

  PackingMode();
  ~PackingMode() override;

  QString id() const override { return QStringLiteral("packing"); }
  QString name() const override { return QStringLiteral("Deformable Packing"); }
  QString toolTip() const override {
    return QStringLiteral("Paint sizes, seed library curves by dart throwing and grow them into a packing");
  }
  QString iconName() const override { return QStringLiteral("view-grid"); }
  void activate(ModeContext& context) override;
  void deactivate() override;
  bool press(const ViewEvent& e) override;
  bool drag(const ViewEvent& e) override;
  bool release(const ViewEvent& e) override;
  QWidget* panel() override;
  void settle() override;

  // The operations behind the panel (and the tests).
  const Settings& settings() const { return settings_; }
  void setSettings(const Settings& s) { settings_ = s; }
  Brush brush() const { return brush_; }
  void setBrush(Brush b) { brush_ = b; }
  double brushRadius() const { return radius_; }
  void setBrushRadius(double r) { radius_ = r; }
  /** The size the brush paints, in model units (0: not set yet, the uniform size is used). */
  double brushValue() const;
  void setBrushValue(double v) { value_ = v; }
  double brushFalloff() const { return falloff_; }
  void setBrushFalloff(double f) { falloff_ = f; }
  /** The size every curve would have without a field: coverage over the count. */
  double uniformSize() const;
  /** The whole field set to the brush's value (one undo step); Clear removes it. */
  void fillSizing();
  void clearSizing();
  /** Seeds the packing on a worker; `seeded` or `failed` follows. */
  void seed();
  bool seeding() const { return seedWorker_.joinable() && !seedDone_->load() && seedWanted_ && seedWanted_->load(); }
  /** Drops the seeding under way: nothing changes (the worker finishes unseen). */
  void cancelSeeding();
  /** Grows (or resumes growing) every unlocked curve in the live solver. */
  void grow();
  /** Stops growing and keeps the state reached, as one undo step. */
  void pause();
  bool growing() const { return growing_; }
  /** The last run of growth was paused, not finished: Grow resumes it. */
  bool paused() const { return paused_; }
  /** The pairs of curves that touch (within d_max) and are not connected yet. */
  int touchingPairs() const;
  /** Connects every touching pair at its closest points (one undo step); how many. */
  int connectContacts();
  /** The packed curves' flat area over the surface's area. */
  double coverage() const;
  commands::Document* document() const { return context_ ? context_->document : nullptr; }

signals:
  void seeded(int curves);
  /** How far the seeding is, a fraction. */
  void seedProgress(double fraction);
  void failed(const QString& reason);
  void growthProgress(int iteration, double energy, double coverage, bool settled);
  void stateChanged();

private:
  struct SeedResult;
  void status(const QString& s) const;
  void dab(const Eigen::Vector3d& at);
  void onSeeded(std::shared_ptr<SeedResult> result);
  void onSolverStepped();
  void finishGrowth(bool settled);
  void joinSeedWorker();

  ModeContext* context_ = nullptr;
  PackingPanel* panel_ = nullptr;
  Settings settings_;
  Brush brush_ = Brush::None;
  double radius_ = 0, value_ = 0, falloff_ = 0.5;
  std::optional<std::vector<double>> strokeBefore_;
  std::vector<std::vector<int>> neighbours_;  ///< control vertices' one-rings, for smoothing
  std::thread seedWorker_;
  std::shared_ptr<std::atomic<bool>> seedDone_ = std::make_shared<std::atomic<bool>>(true);
  std::shared_ptr<std::atomic<bool>> seedWanted_;  ///< false: the result is dropped (cancelled, mode left)
  bool growing_ = false;
  bool paused_ = false;
  std::optional<core::Network> growthBefore_;
  int growthIterations_ = 0;
  mutable double surfaceArea_ = 0;  ///< the limit surface's, computed on first use
  std::vector<QMetaObject::Connection> connections_;
};

}  // namespace cw::plugins
