#include "core/project/starting_project.h"

#include "core/library/presets.h"

namespace cw::core {

Project startingProject() {
  Project p;
  p.library.curves = allPresets();
  return p;
}

}  // namespace cw::core
