#pragma once
#include "views/preferences_dialog.h"

namespace cw::app {

/** The preferences of the last session (QSettings); a missing or out-of-range value (an
 *  edited settings file) falls back to its default. */
views::Preferences loadPreferences();
void savePreferences(const views::Preferences& p);

}  // namespace cw::app
