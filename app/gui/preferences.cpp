#include "app/gui/preferences.h"

#include "core/analysis/material_presets.h"

#include <QSettings>
#include <cmath>

namespace cw::app {
namespace {

// QSettings keys; "autosave/intervalMinutes" predates the dialog and is kept.
constexpr const char* kUnitKey = "preferences/lengthUnit";
constexpr const char* kRodRadiusKey = "preferences/defaultRodRadiusMm";
constexpr const char* kMaterialKey = "preferences/defaultMaterial";
constexpr const char* kAutosaveKey = "autosave/intervalMinutes";

}  // namespace

views::Preferences loadPreferences() {
  const QSettings s;
  views::Preferences p;
  if (s.value(kUnitKey).toString() == QLatin1String("in")) p.lengthUnit = views::LengthUnit::Inch;
  bool ok = false;
  const double radius = s.value(kRodRadiusKey).toDouble(&ok);
  if (ok && std::isfinite(radius) && radius >= views::kMinDefaultRodRadiusMm && radius <= views::kMaxDefaultRodRadiusMm)
    p.defaultRodRadiusMm = radius;
  const QString material = s.value(kMaterialKey).toString();
  p.defaultMaterial = core::findMaterialPreset(material.toStdString())
                          ? material
                          : QString::fromStdString(core::materialPresets().front().name);
  const int minutes = s.value(kAutosaveKey).toInt(&ok);
  if (ok && minutes >= views::kMinAutosaveMinutes && minutes <= views::kMaxAutosaveMinutes) p.autosaveMinutes = minutes;
  return p;
}

void savePreferences(const views::Preferences& p) {
  QSettings s;
  s.setValue(kUnitKey, p.lengthUnit == views::LengthUnit::Inch ? QStringLiteral("in") : QStringLiteral("mm"));
  s.setValue(kRodRadiusKey, p.defaultRodRadiusMm);
  s.setValue(kMaterialKey, p.defaultMaterial);
  s.setValue(kAutosaveKey, p.autosaveMinutes);
}

}  // namespace cw::app
