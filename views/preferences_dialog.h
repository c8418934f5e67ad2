#pragma once
#include "core/project/project.h"
#include "views/length_field.h"

#include <QDialog>
#include <QString>

class QComboBox;
class QDoubleSpinBox;
class QSpinBox;

namespace cw::views {

/** The application's preferences (not a project's): kept between sessions by app/. */
struct Preferences {
  LengthUnit lengthUnit = LengthUnit::Millimetre;
  double defaultRodRadiusMm = core::kDefaultPrintedRodRadiusMm;  ///< a newly imported surface's printed rod radius
  QString defaultMaterial;           ///< a core::materialPresets() name; empty: the first
  int autosaveMinutes = 3;
  bool operator==(const Preferences&) const = default;
};

/** Limits the dialog enforces (and app/ applies to stored values). */
inline constexpr int kMinAutosaveMinutes = 1, kMaxAutosaveMinutes = 120;
inline constexpr double kMinDefaultRodRadiusMm = 0.01, kMaxDefaultRodRadiusMm = 50.0;

/** File > Preferences: units shown, the default rod radius and material, autosave. */
class PreferencesDialog : public QDialog {
  Q_OBJECT
public:
  explicit PreferencesDialog(QWidget* parent = nullptr);
  void setPreferences(const Preferences& p);
  Preferences preferences() const;

private:
  QComboBox *unit_, *material_;
  QDoubleSpinBox* rodRadius_;
  QSpinBox* autosave_;
};

}  // namespace cw::views
