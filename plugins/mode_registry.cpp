#include "plugins/mode_registry.h"

#include "plugins/inspect/inspect_mode.h"
#include "plugins/manual/manual_mode.h"
#include "plugins/packing/packing_mode.h"
#include "plugins/sketch/sketch_mode.h"
#include "plugins/slicing/slice_analogy_mode.h"

namespace cw::plugins {

std::vector<ModeRegistry::Factory> ModeRegistry::builtInFactories() {
  return {
      [] { return std::make_unique<InspectMode>(); },
      [] { return std::make_unique<ManualMode>(); },
      [] { return std::make_unique<PackingMode>(); },
      [] { return std::make_unique<SketchMode>(); },
      [] { return std::make_unique<SliceAnalogyMode>(); },
  };
}

ModeRegistry ModeRegistry::withBuiltIns() {
  ModeRegistry r;
  for (const auto& make : builtInFactories()) r.add(make());
  return r;
}

void ModeRegistry::add(std::unique_ptr<LayoutMode> mode) { modes_.push_back(std::move(mode)); }

LayoutMode* ModeRegistry::find(const QString& id) const {
  for (const auto& m : modes_)
    if (m->id() == id) return m.get();
  return nullptr;
}

bool ModeRegistry::activate(const QString& id, ModeContext& context) {
  LayoutMode* next = find(id);
  if (!next) return false;
  if (next == active_) return true;
  if (active_) active_->deactivate();
  active_ = next;
  active_->activate(context);
  return true;
}

}  // namespace cw::plugins
