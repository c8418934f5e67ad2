#pragma once
#include "core/solver/network.h"
#include "plugins/layout_mode.h"

#include <QObject>
#include <QPoint>
#include <memory>
#include <optional>
#include <vector>

namespace cw::plugins {

class ManualPanel;

/** The forward-design mode of the seed paper (sections 4.1, 4.2): library curves are placed on
 *  the surface one by one, moved, rotated, rescaled, connected and pinned, and the network
 *  deforms live while the solver runs in its worker thread. Every user action is one undo
 *  step holding the network before and after it; the relaxation that follows an action is
 *  folded into that step. Only the edited curve's neighbourhood (connected curves and those
 *  within a distance) moves; the rest stays put, and user-locked curves never move. */
class ManualMode : public QObject, public LayoutMode {
  Q_OBJECT
public:
  enum class Tool { Select, Place, Extrude, Rotate, Scale, Connect, Pin };

  ManualMode();
  ~ManualMode() override;

  QString id() const override { return QStringLiteral("manual"); }
  QString name() const override { return QStringLiteral("Manual Layout"); }
  QString toolTip() const override {
    return QStringLiteral("Place, move, rotate, scale, connect and pin curves on the surface");
  }
  QString iconName() const override { return QStringLiteral("draw-freehand"); }
  void activate(ModeContext& context) override;
  void deactivate() override;
  bool press(const ViewEvent& e) override;
  bool drag(const ViewEvent& e) override;
  bool release(const ViewEvent& e) override;
  bool key(int qtKey, Qt::KeyboardModifiers modifiers) override;
  QWidget* panel() override;
  void settle() override;
  bool relax(const std::vector<int>& curves) override;

  // The operations behind the panel (and the tests).
  Tool tool() const { return tool_; }
  void setTool(Tool tool);
  int libraryCurve() const { return libraryCurve_; }
  void setLibraryCurve(int index);
  double neighbourhoodDistance() const { return neighbourhood_; }
  void setNeighbourhoodDistance(double distance);
  std::optional<int> selected() const { return selected_; }
  void select(std::optional<int> curve);
  void deleteSelected();
  void setSelectedLocked(bool locked);
  void setSelectedTargetScale(double scale);
  void removeConnection(int index);
  void setConnectionAngle(int index, std::optional<double> radians);
  void setConnectionSliding(int index, bool slideA, bool slideB);
  void removePinsOfSelected();
  /** The document while active (the panel reads the library and the network from it). */
  commands::Document* document() const { return context_ ? context_->document : nullptr; }
  /** True while the solver is working (not yet converged) on the network. */
  bool solving() const;
  /** While a Place drag goes on: the curve as it would be placed (3D points), else empty. */
  const std::vector<Eigen::Vector3d>& placePreview() const { return preview_; }

signals:
  void selectionChanged();
  /** The network changed in a way the panel shows (curves, connections, pins, locks). */
  void networkEdited();
  void solverProgress(int iteration, double energy, double iterationsPerSecond, bool converged);

private:
  struct Gesture;
  const core::Network& network() const;
  std::vector<std::vector<Eigen::Vector3d>> positions() const;
  std::vector<int> activeSetAround(const std::vector<int>& curves) const;
  void beginAction(const QString& text);
  void commitAction();
  void applyLive(const core::Network& network);
  void restartSolver(const std::vector<int>& around);
  void stopSolver(bool keepResult);
  void onSolverStepped();
  void onUndoIndexChanged();
  void updateHighlight();
  void status(const QString& text) const;
  bool placeCurve(const ViewEvent& release, bool extrude);
  /** The direction and size a Place or Extrude gesture gives its curve. */
  static std::pair<Eigen::Vector3d, double> placement(const Gesture& g, double surfaceScale);
  void updatePlacePreview();
  /** Connect's click: the first pick, or the second one, which adds the connection. */
  void clickToConnect(int curve, double t);
  void clickToPin(int curve, const Eigen::Vector3d& at);
  double surfaceScale() const;

  ModeContext* context_ = nullptr;
  std::unique_ptr<Gesture> gesture_;
  Tool tool_ = Tool::Select;
  int libraryCurve_ = 0;
  double neighbourhood_ = -1;  ///< negative: 10% of the surface size
  std::optional<int> selected_;
  std::optional<std::pair<int, double>> pendingConnect_;  ///< first pick of a connection
  std::optional<core::Network> before_;  ///< the network when the running action began
  QString actionText_;
  bool solverOurs_ = false;  ///< the running solve belongs to the current document state
  std::vector<int> active_;
  std::vector<Eigen::Vector3d> preview_;  ///< the curve a Place drag would place
  bool previewClosed_ = false;
  std::vector<QMetaObject::Connection> connections_;
  ManualPanel* panel_ = nullptr;
};

}  // namespace cw::plugins
