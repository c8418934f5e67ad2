#pragma once
#include "core/analogy/slice_analogy.h"
#include "core/library/curve_library.h"
#include "core/solver/network.h"
#include "plugins/layout_mode.h"

#include <QObject>
#include <QThreadPool>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

namespace cw::core { class LimitSurface; }

namespace cw::plugins {

class SliceAnalogyPanel;

/** Slice Analogies (seed paper 002_*): the base surface reshaped by an example pair before
 *  ornament is laid on it. The designer picks one or two slice families, an example pair A, A'
 *  from the curve library (the shipped Smoothing and Spikes pairs, or curves drawn in the 2D
 *  editor), optionally paints the region that may change, and previews: the slices before
 *  (white) and after their analogy (crimson) are drawn over the surface. Apply makes the refined,
 *  reshaped mesh the base surface as one undo step, the network kept by closest point. The
 *  pipeline, the new limit surface and the network's transfer run on a worker, with progress
 *  and Cancel; the GUI thread only hands the result over. Painting the region is a selection,
 *  not an edit of the project, so it is not on the undo stack. */
class SliceAnalogyMode : public QObject, public LayoutMode {
  Q_OBJECT
public:
  enum class RegionTool { None, Paint, Erase };
  struct Family {
    bool enabled = true;
    core::SliceFamilyKind kind = core::SliceFamilyKind::Parallel;
    int axis = 0;  ///< 0, 1, 2: x, y, z (the planes' normal, the rotation axis or the view direction)
    int count = 20;
    bool operator==(const Family&) const = default;
  };
  struct Settings {
    Family first{true, core::SliceFamilyKind::Parallel, 0, 20};
    Family second{false, core::SliceFamilyKind::Parallel, 2, 20};
    int level = 2;
    int exampleA = -1, exampleAPrime = -1;  ///< library curves; -1: none chosen
    double exampleLength = 0;  ///< 0: a quarter of the surface's diagonal
    double radius = 0;         ///< 0: half the plane spacing
    bool keepSide = true;
    bool operator==(const Settings&) const = default;
  };

  SliceAnalogyMode();
  ~SliceAnalogyMode() override;

  QString id() const override { return QStringLiteral("slicing"); }
  QString name() const override { return QStringLiteral("Slice Analogies"); }
  QString toolTip() const override {
    return QStringLiteral("Reshape the surface by an example pair, through families of slice curves");
  }
  QString iconName() const override { return QStringLiteral("view-sort-ascending"); }
  void activate(ModeContext& context) override;
  void deactivate() override;
  bool press(const ViewEvent& e) override;
  bool drag(const ViewEvent& e) override;
  bool release(const ViewEvent& e) override;
  QWidget* panel() override;

  const Settings& settings() const { return settings_; }
  /** New settings make the preview stale (it is cleared). */
  void setSettings(const Settings& s);
  RegionTool regionTool() const { return tool_; }
  void setRegionTool(RegionTool t) { tool_ = t; }
  double brushRadius() const { return brushRadius_; }
  void setBrushRadius(double r) { brushRadius_ = r; }
  /** One flag per control vertex; empty: the whole surface may change. */
  const std::vector<char>& region() const { return region_; }
  void clearRegion();

  /** Adds a shipped example pair to the library (one undo step) and chooses it as A and A'. */
  void addShippedExample(const QString& name);
  /** The document's library, for the panel's choices (null when not active). */
  const core::CurveLibrary* library() const;

  /** Starts the pipeline on a worker; false (and a status line) when it cannot start. */
  bool preview();
  /** Applies the preview when it is of the current surface and settings; else previews first
   *  and applies when that is done. */
  bool apply();
  void cancel();
  bool busy() const { return job_ != nullptr; }
  bool hasPreview() const { return outcome_ != nullptr; }
  /** What the last preview found, for the panel (slices, moved vertices, seconds). */
  QString summary() const { return summary_; }
  /** The options the pipeline runs with now (families, level, example length, radius, region). */
  core::SliceAnalogyOptions options() const;

signals:
  void progressed(double fraction);
  /** Busy, preview or summary changed. */
  void stateChanged();

private:
  struct Job;
  struct Outcome;
  commands::Document* document() const { return context_ ? context_->document : nullptr; }
  void status(const QString& s) const;
  void paintAt(const Eigen::Vector3d& at);
  void showRegion() const;
  void showPreview() const;
  void finish(std::shared_ptr<Job> job);
  /** Whether the preview was made of what the document, the settings and the region are now. */
  bool outcomeIsCurrent() const;
  void commit();
  /** Settings, region or document changed: a preview on its way or shown is of the past. */
  void invalidate();
  void clearPreview();

  ModeContext* context_ = nullptr;
  Settings settings_;
  RegionTool tool_ = RegionTool::None;
  double brushRadius_ = 0;
  std::vector<char> region_;
  /** The mesh the region was painted on: after an undo brings that mesh back, so does it. */
  core::ControlMesh regionMesh_;
  std::vector<char> savedRegion_;
  bool painting_ = false;
  std::shared_ptr<Job> job_;
  std::shared_ptr<const Outcome> outcome_;
  bool applyWhenDone_ = false;
  QString summary_;
  QThreadPool pool_;
  SliceAnalogyPanel* panel_ = nullptr;
  std::vector<QMetaObject::Connection> connections_;
};

}  // namespace cw::plugins
