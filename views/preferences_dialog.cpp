#include "views/preferences_dialog.h"

#include "core/analysis/material_presets.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSpinBox>
#include <QVBoxLayout>

namespace cw::views {

PreferencesDialog::PreferencesDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Preferences"));
  setObjectName("preferencesDialog");
  auto* form = new QFormLayout;
  unit_ = new QComboBox(this);
  unit_->setObjectName("preferencesUnit");
  unit_->addItem(tr("Millimetres (mm)"), static_cast<int>(LengthUnit::Millimetre));
  unit_->addItem(tr("Inches (in)"), static_cast<int>(LengthUnit::Inch));
  unit_->setToolTip(tr("The unit printed lengths are shown and typed in"));
  form->addRow(tr("Lengths in"), unit_);
  rodRadius_ = makeLengthField(this, "preferencesRodRadius", kMinDefaultRodRadiusMm, kMaxDefaultRodRadiusMm, 3,
                               tr("The printed rod radius a newly imported surface starts with"));
  rodRadius_->setSingleStep(0.05);
  form->addRow(tr("Default rod radius"), rodRadius_);
  material_ = new QComboBox(this);
  material_->setObjectName("preferencesMaterial");
  for (const core::MaterialPreset& m : core::materialPresets()) material_->addItem(QString::fromStdString(m.name));
  material_->setToolTip(tr("The material a project's first analysis assumes"));
  form->addRow(tr("Default material"), material_);
  autosave_ = new QSpinBox(this);
  autosave_->setObjectName("preferencesAutosave");
  autosave_->setRange(kMinAutosaveMinutes, kMaxAutosaveMinutes);
  autosave_->setSuffix(tr(" min"));
  autosave_->setToolTip(tr("How often unsaved work is written to the recovery file"));
  form->addRow(tr("Autosave every"), autosave_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
  setPreferences({});
}

void PreferencesDialog::setPreferences(const Preferences& p) {
  unit_->setCurrentIndex(std::max(0, unit_->findData(static_cast<int>(p.lengthUnit))));
  rodRadius_->setValue(p.defaultRodRadiusMm);
  material_->setCurrentIndex(std::max(0, material_->findText(p.defaultMaterial)));
  autosave_->setValue(p.autosaveMinutes);
}

Preferences PreferencesDialog::preferences() const {
  Preferences p;
  p.lengthUnit = static_cast<LengthUnit>(unit_->currentData().toInt());
  p.defaultRodRadiusMm = rodRadius_->value();
  p.defaultMaterial = material_->currentText();
  p.autosaveMinutes = autosave_->value();
  return p;
}

}  // namespace cw::views
