#pragma once
#include "core/project/project.h"

namespace cw::core {

/** What a new project starts with: no mesh, the built-in curves in its library (so a designer
 *  can place a curve at once). */
Project startingProject();

}  // namespace cw::core
