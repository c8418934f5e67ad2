#include "plugins/manual/manual_panel.h"

#include "commands/document.h"
#include "plugins/manual/manual_mode.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>

namespace cw::plugins {

ManualPanel::ManualPanel(ManualMode& mode, QWidget* parent) : QWidget(parent), mode_(mode) {
  setObjectName("manualPanel");
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildToolBox());
  layout->addWidget(buildPlaceBox());
  layout->addWidget(buildCurveBox());
  layout->addWidget(buildConnectionBox());
  solver_ = new QLabel(tr("Solver idle"), this);
  solver_->setObjectName("solverStatus");
  layout->addWidget(solver_);
  layout->addStretch(1);

  connect(&mode_, &ManualMode::selectionChanged, this, &ManualPanel::refreshSelection);
  connect(&mode_, &ManualMode::networkEdited, this, &ManualPanel::refreshSelection);
  connect(&mode_, &ManualMode::solverProgress, this, [this](int it, double energy, double ips, bool converged) {
    refreshInfo();  // the scale grows live; the editable fields stay as the designer left them
    solver_->setText(converged ? tr("Settled after %1 iterations, energy %2").arg(it).arg(energy, 0, 'g', 5)
                               : tr("%1 it/s, iteration %2, energy %3").arg(ips, 0, 'f', 1).arg(it).arg(energy, 0, 'g', 5));
  });
  refresh();
}

QWidget* ManualPanel::buildToolBox() {
  auto* toolBox = new QGroupBox(tr("Tool"), this);
  auto* grid = new QGridLayout(toolBox);
  tools_ = new QButtonGroup(this);
  const std::pair<ManualMode::Tool, QString> tools[] = {
      {ManualMode::Tool::Select, tr("Select / Move")}, {ManualMode::Tool::Place, tr("Place")},
      {ManualMode::Tool::Extrude, tr("Extrude")},      {ManualMode::Tool::Rotate, tr("Rotate")},
      {ManualMode::Tool::Scale, tr("Scale")},          {ManualMode::Tool::Connect, tr("Connect")},
      {ManualMode::Tool::Pin, tr("Pin")}};
  int i = 0;
  for (const auto& [tool, label] : tools) {
    auto* b = new QToolButton(toolBox);
    b->setText(label);
    b->setCheckable(true);
    b->setObjectName(QStringLiteral("tool_%1").arg(static_cast<int>(tool)));
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    b->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
    tools_->addButton(b, static_cast<int>(tool));
    grid->addWidget(b, i / 2, i % 2);
    ++i;
  }
  connect(tools_, &QButtonGroup::idClicked, this, [this](int id) { mode_.setTool(static_cast<ManualMode::Tool>(id)); });

  return toolBox;
}

QWidget* ManualPanel::buildPlaceBox() {
  auto* placeBox = new QGroupBox(tr("Placing"), this);
  auto* form = new QFormLayout(placeBox);
  libraryCurve_ = new QComboBox(placeBox);
  libraryCurve_->setObjectName("libraryCurve");
  connect(libraryCurve_, &QComboBox::currentIndexChanged, this, [this](int index) {
    if (!updating_ && index >= 0) mode_.setLibraryCurve(index);
  });
  neighbourhood_ = new QDoubleSpinBox(placeBox);
  neighbourhood_->setObjectName("neighbourhood");
  neighbourhood_->setRange(0, 1e4);
  neighbourhood_->setDecimals(4);
  neighbourhood_->setSpecialValueText(tr("auto (10% of size)"));
  neighbourhood_->setToolTip(tr("Curves within this distance of the edited one move with it"));
  connect(neighbourhood_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!updating_) mode_.setNeighbourhoodDistance(v > 0 ? v : -1);
  });
  form->addRow(tr("Library curve"), libraryCurve_);
  form->addRow(tr("Neighbourhood"), neighbourhood_);

  return placeBox;
}

QWidget* ManualPanel::buildCurveBox() {
  auto* curveBox = new QGroupBox(tr("Selected curve"), this);
  auto* cform = new QFormLayout(curveBox);
  curveInfo_ = new QLabel(tr("none"), curveBox);
  curveInfo_->setObjectName("curveInfo");
  targetScale_ = new QDoubleSpinBox(curveBox);
  targetScale_->setObjectName("targetScale");
  targetScale_->setRange(1e-5, 1e5);
  targetScale_->setDecimals(5);
  connect(targetScale_, &QDoubleSpinBox::editingFinished, this, [this] {
    if (!updating_) mode_.setSelectedTargetScale(targetScale_->value());
  });
  locked_ = new QCheckBox(tr("Locked"), curveBox);
  connect(locked_, &QCheckBox::toggled, this, [this](bool on) {
    if (!updating_) mode_.setSelectedLocked(on);
  });
  deleteCurve_ = new QPushButton(tr("Delete"), curveBox);
  connect(deleteCurve_, &QPushButton::clicked, this, [this] { mode_.deleteSelected(); });
  removePins_ = new QPushButton(tr("Remove pins"), curveBox);
  connect(removePins_, &QPushButton::clicked, this, [this] { mode_.removePinsOfSelected(); });
  cform->addRow(curveInfo_);
  cform->addRow(tr("Target scale"), targetScale_);
  cform->addRow(locked_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(deleteCurve_);
  buttons->addWidget(removePins_);
  cform->addRow(buttons);

  return curveBox;
}

QWidget* ManualPanel::buildConnectionBox() {
  auto* connBox = new QGroupBox(tr("Connections of the selected curve"), this);
  auto* kform = new QFormLayout(connBox);
  connections_ = new QListWidget(connBox);
  connections_->setObjectName("connections");
  connections_->setMaximumHeight(90);
  angle_ = new QDoubleSpinBox(connBox);
  angle_->setRange(0, 180);
  angle_->setSuffix(tr(" deg"));
  freeAngle_ = new QCheckBox(tr("free angle"), connBox);
  slideA_ = new QCheckBox(tr("slides on this curve"), connBox);
  slideB_ = new QCheckBox(tr("slides on the other"), connBox);
  removeConnection_ = new QPushButton(tr("Remove connection"), connBox);
  kform->addRow(connections_);
  auto* angleRow = new QHBoxLayout;
  angleRow->addWidget(angle_);
  angleRow->addWidget(freeAngle_);
  kform->addRow(tr("Angle"), angleRow);
  kform->addRow(slideA_);
  kform->addRow(slideB_);
  kform->addRow(removeConnection_);
  auto applyAngle = [this] {
    if (updating_ || selectedConnection() < 0) return;
    mode_.setConnectionAngle(selectedConnection(), freeAngle_->isChecked()
                                                       ? std::nullopt
                                                       : std::optional<double>(angle_->value() * M_PI / 180.0));
  };
  connect(angle_, &QDoubleSpinBox::editingFinished, this, applyAngle);
  connect(freeAngle_, &QCheckBox::toggled, this, applyAngle);
  auto applySlide = [this] {
    const int k = selectedConnection();
    if (updating_ || k < 0) return;
    const auto& c = mode_.document()->network().connections()[k];
    const bool selectedIsA = mode_.selected() && c.curveA == *mode_.selected();
    mode_.setConnectionSliding(k, selectedIsA ? slideA_->isChecked() : slideB_->isChecked(),
                               selectedIsA ? slideB_->isChecked() : slideA_->isChecked());
  };
  connect(slideA_, &QCheckBox::toggled, this, applySlide);
  connect(slideB_, &QCheckBox::toggled, this, applySlide);
  connect(removeConnection_, &QPushButton::clicked, this, [this] {
    if (selectedConnection() >= 0) mode_.removeConnection(selectedConnection());
  });
  connect(connections_, &QListWidget::currentRowChanged, this, [this] { refreshSelection(); });

  return connBox;
}

void ManualPanel::refresh() {
  refreshLibrary();
  refreshSelection();
  if (auto* b = tools_->button(static_cast<int>(mode_.tool()))) b->setChecked(true);
}

void ManualPanel::refreshLibrary() {
  updating_ = true;
  libraryCurve_->clear();
  if (auto* doc = mode_.document()) {
    for (const auto& c : doc->library().curves) libraryCurve_->addItem(QString::fromStdString(c.name));
    libraryCurve_->setCurrentIndex(std::min(mode_.libraryCurve(), libraryCurve_->count() - 1));
    libraryCurve_->setPlaceholderText(tr("(empty: add a curve in the Curve Library)"));
    if (!connectedToLibrary_) {
      connect(doc, &commands::Document::libraryReset, this, &ManualPanel::refreshLibrary);
      connect(doc, &commands::Document::libraryChanged, this, &ManualPanel::refreshLibrary);
      // A new or opened project: nothing of the previous one may stay on show.
      connect(doc, &commands::Document::documentReset, this, [this] {
        refreshLibrary();
        solver_->setText(tr("Solver idle"));
      });
      connectedToLibrary_ = true;
    }
  }
  updating_ = false;
}

int ManualPanel::selectedConnection() const {
  const QListWidgetItem* item = connections_->currentItem();
  return item ? item->data(Qt::UserRole).toInt() : -1;
}

void ManualPanel::refreshInfo() {
  auto* doc = mode_.document();
  const auto sel = mode_.selected();
  if (!doc || !sel || *sel >= doc->network().curveCount()) return;
  const auto& c = doc->network().curve(*sel);
  curveInfo_->setText(tr("curve %1: %2 vertices, %3\nscale %4")
                          .arg(*sel)
                          .arg(c.rest.vertexCount())
                          .arg(c.rest.closed ? tr("closed") : tr("open"))
                          .arg(c.scale, 0, 'g', 5));
}

void ManualPanel::refreshSelection() {
  updating_ = true;
  auto* doc = mode_.document();
  const auto sel = mode_.selected();
  const bool has = doc && sel && *sel < doc->network().curveCount();
  for (QWidget* w : std::initializer_list<QWidget*>{targetScale_, locked_, deleteCurve_, removePins_}) w->setEnabled(has);
  const int keep = selectedConnection();
  connections_->clear();
  if (!has) {
    curveInfo_->setText(tr("none (click a curve with Select)"));
  } else {
    const auto& net = doc->network();
    const auto& c = net.curve(*sel);
    refreshInfo();
    targetScale_->setValue(c.targetScale.value_or(c.scale));
    locked_->setChecked(net.isLocked(*sel));
    for (int k = 0; k < static_cast<int>(net.connections().size()); ++k) {
      const auto& con = net.connections()[k];
      if (con.curveA != *sel && con.curveB != *sel) continue;
      const int other = con.curveA == *sel ? con.curveB : con.curveA;
      auto* item = new QListWidgetItem(tr("to curve %1").arg(other), connections_);
      item->setData(Qt::UserRole, k);
      if (k == keep) connections_->setCurrentItem(item);
    }
  }
  const int k = selectedConnection();
  for (QWidget* w : std::initializer_list<QWidget*>{angle_, freeAngle_, slideA_, slideB_, removeConnection_})
    w->setEnabled(k >= 0);
  if (k >= 0) {
    const auto& con = doc->network().connections()[k];
    freeAngle_->setChecked(!con.angle);
    angle_->setValue(con.angle.value_or(M_PI / 2) * 180.0 / M_PI);
    const bool selectedIsA = con.curveA == *sel;
    slideA_->setChecked(selectedIsA ? con.slideA : con.slideB);
    slideB_->setChecked(selectedIsA ? con.slideB : con.slideA);
  }
  updating_ = false;
}

}  // namespace cw::plugins
