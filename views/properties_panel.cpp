#include "views/properties_panel.h"

#include "views/length_field.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QSpinBox>
#include <QVBoxLayout>

namespace cw::views {

PropertiesPanel::PropertiesPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* surfaceBox = new QGroupBox(tr("Surface"), this);
  auto* surfaceLayout = new QVBoxLayout(surfaceBox);
  summary_ = new QLabel(tr("No mesh loaded"), surfaceBox);
  summary_->setObjectName("meshSummary");
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  surfaceLayout->addWidget(summary_);
  layout->addWidget(surfaceBox);

  auto* paramBox = new QGroupBox(tr("Parameters"), this);
  auto* form = new QFormLayout(paramBox);
  rodRadius_ = new QDoubleSpinBox(paramBox);
  rodRadius_->setObjectName("rodRadius");
  rodRadius_->setDecimals(5);
  rodRadius_->setRange(1e-5, 1e3);
  rodRadius_->setSingleStep(0.001);
  rodRadius_->setToolTip(tr("Printed curve radius, in model units"));
  modelSize_ = new LengthField(paramBox);
  modelSize_->setObjectName("modelSize");
  modelSize_->setRange(0.1, 1e5);
  modelSize_->setToolTip(tr("The surface's bounding-box diagonal when printed"));
  level_ = new QSpinBox(paramBox);
  level_->setObjectName("displayLevel");
  level_->setRange(0, 6);
  level_->setToolTip(tr("Subdivision level of the displayed smooth surface"));
  form->addRow(tr("Rod radius"), rodRadius_);
  form->addRow(tr("Printed size"), modelSize_);
  form->addRow(tr("Display level"), level_);
  layout->addWidget(paramBox);
  layout->addStretch(1);

  auto emitEdit = [this] {
    if (!updating_) emit parametersEdited(parameters());
  };
  // editingFinished, not valueChanged: typing "0.015" is one edit, not four undo steps.
  connect(rodRadius_, &QDoubleSpinBox::editingFinished, this, emitEdit);
  connect(modelSize_, &QDoubleSpinBox::editingFinished, this, emitEdit);
  connect(level_, &QSpinBox::editingFinished, this, emitEdit);
  setParameters({});
}

void PropertiesPanel::setMeshSummary(const QString& text) { summary_->setText(text); }

void PropertiesPanel::setParameters(const core::ProjectParameters& p) {
  updating_ = true;
  rodRadius_->setValue(p.rodRadius);
  modelSize_->setValue(p.modelSizeMm);
  level_->setValue(p.displaySubdivisionLevel);
  updating_ = false;
}

core::ProjectParameters PropertiesPanel::parameters() const {
  core::ProjectParameters p;
  p.rodRadius = rodRadius_->value();
  p.modelSizeMm = modelSize_->value();
  p.displaySubdivisionLevel = level_->value();
  return p;
}

}  // namespace cw::views
