#pragma once
#include "plugins/layout_mode.h"

#include <functional>
#include <memory>
#include <vector>

namespace cw::plugins {

/** All layout modes, built-in ones registered at start-up. One instance per application
 *  window; the registry owns the modes and knows which one is active. */
class ModeRegistry {
public:
  using Factory = std::function<std::unique_ptr<LayoutMode>()>;

  /** Built-in mode factories, in toolbar order. Each plugin adds itself here. */
  static std::vector<Factory> builtInFactories();

  /** A registry holding one instance of every built-in mode. */
  static ModeRegistry withBuiltIns();

  void add(std::unique_ptr<LayoutMode> mode);
  const std::vector<std::unique_ptr<LayoutMode>>& modes() const { return modes_; }
  LayoutMode* find(const QString& id) const;

  /** Deactivates the current mode and activates `id`; false for an unknown id. */
  bool activate(const QString& id, ModeContext& context);
  LayoutMode* active() const { return active_; }

private:
  std::vector<std::unique_ptr<LayoutMode>> modes_;
  LayoutMode* active_ = nullptr;
};

}  // namespace cw::plugins
