#pragma once
#include "plugins/layout_mode.h"

namespace cw::plugins {

/** The default mode: the camera orbits freely; a click on the surface reports the picked
 *  point in the status bar. It changes nothing in the document. */
class InspectMode : public LayoutMode {
public:
  QString id() const override { return QStringLiteral("inspect"); }
  QString name() const override { return QStringLiteral("Inspect"); }
  QString toolTip() const override { return QStringLiteral("Orbit the view; click the surface to read a point"); }
  QString iconName() const override { return QStringLiteral("edit-find"); }
  void activate(ModeContext& context) override;
  void deactivate() override;
  bool press(const ViewEvent& e) override;

  /** The last picked point, for the panel and tests. */
  const std::optional<Eigen::Vector3d>& lastPick() const { return lastPick_; }

private:
  ModeContext* context_ = nullptr;
  std::optional<Eigen::Vector3d> lastPick_;
};

}  // namespace cw::plugins
