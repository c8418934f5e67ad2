#include "views/analysis_panel.h"

#include "core/analysis/material_presets.h"
#include "views/length_field.h"
#include "views/plot_widget.h"
#include "views/scrolling_content.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

namespace cw::views {

namespace {

QDoubleSpinBox* spin(QWidget* parent, const char* name, double lo, double hi, int decimals, const QString& suffix,
                     const QString& tip) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSuffix(suffix);
  s->setToolTip(tip);
  return s;
}

constexpr int kMaterialBoxCharacters = 12;

/** Whether the field shows `value` (at its decimals). */
bool showsValue(const QDoubleSpinBox* s, double value) { return s->textFromValue(s->value()) == s->textFromValue(value); }

}  // namespace

AnalysisPanel::AnalysisPanel(QWidget* parent) : QWidget(parent) {
  QWidget* content = scrollingContent(this);
  auto* layout = new QVBoxLayout(content);
  buildSettings(layout);
  buildRunControls(layout);
  buildResultViews(layout);
  buildWeakSpots(layout);
  setSettings({});
  setRunning(false);
}

void AnalysisPanel::buildSettings(QVBoxLayout* layout) {
  auto* form = new QFormLayout;
  radius_ = makeLengthField(this, "analysisSearchRadius", 1e-3, 1e4, 3, tr("Virtual edges link nodes of different curves closer than this"));
  modes_ = new QSpinBox(this);
  modes_->setObjectName("analysisModeCount");
  modes_->setRange(1, 200);
  modes_->setToolTip(tr("Number of lowest deformation modes (rigid-body modes are excluded)"));
  material_ = new QComboBox(this);
  material_->setObjectName("analysisMaterial");
  material_->setToolTip(tr("Fills in the material's stiffness, Poisson ratio and density"));
  // Long preset names must not widen the dock (it would scroll sideways): the box elides them.
  material_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  material_->setMinimumContentsLength(kMaterialBoxCharacters);
  for (const core::MaterialPreset& m : core::materialPresets()) material_->addItem(QString::fromStdString(m.name));
  material_->addItem(tr("Custom"));
  youngs_ = spin(this, "analysisYoungsModulus", 1.0, 1e6, 1, tr(" MPa"), tr("Young's modulus E (PA12: about 1700 MPa)"));
  poisson_ = spin(this, "analysisPoissonRatio", 0.0, 0.499, 3, {}, tr("Poisson ratio (PA12: about 0.4)"));
  density_ = spin(this, "analysisDensity", 0.01, 30.0, 2, tr(" g/cm³"), tr("Density of the printed part (PA12: about 1.01 g/cm³)"));
  rod_ = makeLengthField(this, "analysisRodRadius", 1e-3, 1e3, 3, tr("Printed rod radius"));
  form->addRow(tr("Search radius"), radius_);
  form->addRow(tr("Modes"), modes_);
  form->addRow(tr("Material"), material_);
  form->addRow(tr("Young's modulus"), youngs_);
  form->addRow(tr("Poisson ratio"), poisson_);
  form->addRow(tr("Density"), density_);
  form->addRow(tr("Rod radius"), rod_);
  layout->addLayout(form);
  connect(material_, &QComboBox::activated, this, &AnalysisPanel::applyMaterialChoice);
  for (QDoubleSpinBox* s : {youngs_, poisson_, density_})
    connect(s, &QDoubleSpinBox::valueChanged, this, [this] { showMatchingMaterial(); });
}

void AnalysisPanel::applyMaterialChoice(int index) {
  const auto& presets = core::materialPresets();
  if (index < 0 || index >= static_cast<int>(presets.size())) return;  // Custom keeps the fields
  const core::MaterialPreset& m = presets[static_cast<std::size_t>(index)];
  youngs_->setValue(m.youngsModulusMpa);
  poisson_->setValue(m.poissonRatio);
  density_->setValue(m.densityGPerCm3);
}

void AnalysisPanel::showMatchingMaterial() {
  // The combo names the preset the three fields match, or Custom once one is edited.
  const auto& presets = core::materialPresets();
  int match = static_cast<int>(presets.size());
  for (std::size_t i = 0; i < presets.size(); ++i) {
    const core::MaterialPreset& m = presets[i];
    if (showsValue(youngs_, m.youngsModulusMpa) && showsValue(poisson_, m.poissonRatio) &&
        showsValue(density_, m.densityGPerCm3))
      match = static_cast<int>(i);
  }
  const QSignalBlocker block(material_);
  material_->setCurrentIndex(match);
}

void AnalysisPanel::buildRunControls(QVBoxLayout* layout) {
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Run"), this);
  run_->setObjectName("analysisRun");
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setObjectName("analysisCancel");
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  layout->addLayout(buttons);
  auto* snapshot = new QHBoxLayout;
  keep_ = new QPushButton(tr("Keep as A"), this);
  keep_->setObjectName("analysisKeepA");
  keep_->setToolTip(tr("Keep this result as the 'before' of a before/after comparison"));
  compare_ = new QPushButton(tr("Compare A / B"), this);
  compare_->setObjectName("analysisCompare");
  compare_->setToolTip(tr("Show the kept result A beside the current one B"));
  snapshot->addWidget(keep_);
  snapshot->addWidget(compare_);
  layout->addLayout(snapshot);
  progress_ = new QProgressBar(this);
  progress_->setObjectName("analysisProgress");
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  layout->addWidget(progress_);
  status_ = new QLabel(tr("Not run yet."), this);
  status_->setObjectName("analysisStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  connect(run_, &QPushButton::clicked, this, [this] { emit runRequested(settings()); });
  connect(cancel_, &QPushButton::clicked, this, &AnalysisPanel::cancelRequested);
  connect(keep_, &QPushButton::clicked, this, &AnalysisPanel::keepRequested);
  connect(compare_, &QPushButton::clicked, this, &AnalysisPanel::compareRequested);
}

void AnalysisPanel::buildResultViews(QVBoxLayout* layout) {
  spectrum_ = new PlotWidget(this);
  spectrum_->setObjectName("analysisSpectrum");
  spectrum_->setTitle(tr("Eigenvalue spectrum"));
  spectrum_->setAxisLabels(tr("mode"), tr("lambda (1/s^2)"));
  spectrum_->setLogY(true);  // eigenvalues span decades
  spectrum_->setMinimumHeight(160);
  layout->addWidget(spectrum_, 1);

  auto* colours = new QFormLayout;
  colourLo_ = spin(this, "analysisColourMin", 0.0, 1e9, 4, {}, tr("Scores at or below this are drawn blue"));
  colourHi_ = spin(this, "analysisColourMax", 0.0, 1e9, 4, {}, tr("Scores at or above this are drawn red"));
  colourHi_->setValue(1.0);
  colours->addRow(tr("Colour from score"), colourLo_);
  colours->addRow(tr("to score"), colourHi_);
  layout->addLayout(colours);
  for (QDoubleSpinBox* b : {colourLo_, colourHi_})
    connect(b, &QDoubleSpinBox::editingFinished, this, [this] { emit colourRangeChanged(colourMin(), colourMax()); });

  auto* modeRow = new QFormLayout;
  shownMode_ = new QSpinBox(this);
  shownMode_->setObjectName("analysisShownMode");
  shownMode_->setRange(0, 0);
  shownMode_->setSpecialValueText(tr("none"));
  shownMode_->setToolTip(tr("Animate the network along this deformation mode"));
  amplitude_ = makeLengthField(this, "analysisModeAmplitude", 0.01, 1e4, 2, tr("Largest displacement shown"));
  amplitude_->setValue(5.0);
  modeRow->addRow(tr("Show mode"), shownMode_);
  modeRow->addRow(tr("Amplitude"), amplitude_);
  layout->addLayout(modeRow);
  auto emitMode = [this] { emit modeViewChanged(shownMode(), modeAmplitudeMm()); };
  connect(shownMode_, &QSpinBox::valueChanged, this, emitMode);
  connect(amplitude_, &QDoubleSpinBox::valueChanged, this, emitMode);
}

void AnalysisPanel::buildWeakSpots(QVBoxLayout* layout) {
  layout->addWidget(new QLabel(tr("Weak spots (click to show):"), this));
  weakSpots_ = new QListWidget(this);
  weakSpots_->setObjectName("analysisWeakSpots");
  layout->addWidget(weakSpots_, 1);
  auto* edits = new QHBoxLayout;
  connectSpot_ = new QPushButton(tr("Connect Weak Spot"), this);
  connectSpot_->setObjectName("analysisConnectSpot");
  connectSpot_->setToolTip(tr("Add the connection across the selected weak spot (one undo step)"));
  convertContacts_ = new QPushButton(tr("Convert Contacts"), this);
  convertContacts_->setObjectName("analysisConvertContacts");
  convertContacts_->setToolTip(tr("Turn touching curves, which fuse when printed, into connections you can see and edit"));
  edits->addWidget(connectSpot_);
  edits->addWidget(convertContacts_);
  layout->addLayout(edits);
  connect(weakSpots_, &QListWidget::currentRowChanged, this, [this](int row) {
    setRunning(running_);  // Connect follows the selection
    if (row >= 0) emit weakSpotActivated(row);
  });
  connect(connectSpot_, &QPushButton::clicked, this, [this] {
    if (weakSpots_->currentRow() >= 0) emit connectWeakSpotRequested(weakSpots_->currentRow());
  });
  connect(convertContacts_, &QPushButton::clicked, this, &AnalysisPanel::convertContactsRequested);
}

AnalysisSettings AnalysisPanel::settings() const {
  AnalysisSettings s;
  s.searchRadiusMm = radius_->value();
  s.modeCount = modes_->value();
  s.youngsModulusMpa = youngs_->value();
  s.poissonRatio = poisson_->value();
  s.densityGPerCm3 = density_->value();
  s.rodRadiusMm = rod_->value();
  return s;
}

void AnalysisPanel::setSettings(const AnalysisSettings& s) {
  radius_->setValue(s.searchRadiusMm);
  modes_->setValue(s.modeCount);
  youngs_->setValue(s.youngsModulusMpa);
  poisson_->setValue(s.poissonRatio);
  density_->setValue(s.densityGPerCm3);
  rod_->setValue(s.rodRadiusMm);
}

void AnalysisPanel::setRunning(bool running) {
  running_ = running;
  run_->setEnabled(!running);
  cancel_->setEnabled(running);
  const bool haveResult = !result_.eigenvalues.empty();
  keep_->setEnabled(!running && haveResult);
  compare_->setEnabled(!running && haveResult && kept_);
  // A connection joins two different curves; a spot between far parts of one curve needs a
  // new curve instead.
  const int row = weakSpots_->currentRow();
  const bool joinable = row >= 0 && row < static_cast<int>(result_.weakSpots.size()) &&
                        result_.weakSpots[static_cast<std::size_t>(row)].curveA !=
                            result_.weakSpots[static_cast<std::size_t>(row)].curveB;
  connectSpot_->setEnabled(!running && joinable);
  convertContacts_->setEnabled(!running && result_.contactCount > 0);
  convertContacts_->setText(result_.contactCount > 0 ? tr("Convert %n Contact(s)", nullptr, result_.contactCount)
                                                     : tr("Convert Contacts"));
  if (running) progress_->setValue(0);
}

void AnalysisPanel::setSnapshotKept(bool kept) {
  kept_ = kept;
  setRunning(running_);
}

void AnalysisPanel::setProgress(double fraction) {
  progress_->setValue(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000.0 + 0.5));
}

void AnalysisPanel::setStatus(const QString& text) { status_->setText(text); }

void AnalysisPanel::setResult(const AnalysisResultRows& result) {
  result_ = result;
  PlotWidget::Series bars;
  bars.color = QColor(40, 110, 200);
  bars.style = PlotWidget::Style::Bars;
  for (std::size_t i = 0; i < result.eigenvalues.size(); ++i) {
    bars.x.push_back(static_cast<double>(i + 1));  // modes numbered from 1, as a designer counts
    bars.y.push_back(result.eigenvalues[i]);
  }
  // PlotWidget fits its range to the data, which would put the end bars on the frame and give
  // the lowest bar no height on a log axis: an invisible series pads the range.
  PlotWidget::Series pad;
  pad.color = Qt::transparent;
  pad.style = PlotWidget::Style::Points;
  if (!bars.y.empty()) {
    const auto [lo, hi] = std::minmax_element(bars.y.begin(), bars.y.end());
    pad.x = {0.4, bars.x.back() + 0.6};
    pad.y = {*lo > 0 ? *lo / 3.0 : *lo, *hi > 0 ? *hi * 1.5 : *hi};
  }
  spectrum_->setSeries({bars, pad});
  weakSpots_->blockSignals(true);  // refilling is not a click
  weakSpots_->clear();
  for (std::size_t i = 0; i < result.weakSpots.size(); ++i) {
    const AnalysisWeakSpotRow& w = result.weakSpots[i];
    weakSpots_->addItem(tr("%1. score %2  (mode %3, curves %4-%5)")
                            .arg(i + 1)
                            .arg(w.score, 0, 'g', 4)
                            .arg(w.mode + 1)
                            .arg(w.curveA)
                            .arg(w.curveB));
  }
  weakSpots_->blockSignals(false);
  shownMode_->setValue(0);  // a new result stops the old animation
  shownMode_->setRange(0, static_cast<int>(result.eigenvalues.size()));
  setRunning(running_);
  status_->setText(tr("%1 modes (%2 rigid excluded), %3 virtual edges; peak score %4, mean %5")
                       .arg(result.eigenvalues.size())
                       .arg(result.rigidModesExcluded)
                       .arg(result.virtualEdgeCount)
                       .arg(result.peakScore, 0, 'g', 4)
                       .arg(result.meanScore, 0, 'g', 4));
}

void AnalysisPanel::setColourRange(double lo, double hi) {
  colourLo_->setValue(lo);
  colourHi_->setValue(hi);
}

double AnalysisPanel::colourMin() const { return colourLo_->value(); }
double AnalysisPanel::colourMax() const { return colourHi_->value(); }

int AnalysisPanel::shownMode() const { return shownMode_->value(); }
void AnalysisPanel::setShownMode(int mode) { shownMode_->setValue(mode); }
double AnalysisPanel::modeAmplitudeMm() const { return amplitude_->value(); }

void AnalysisPanel::clearResult() {
  shownMode_->setValue(0);
  shownMode_->setRange(0, 0);
  result_ = {};
  setRunning(running_);
  spectrum_->clear();
  weakSpots_->clear();
}

}  // namespace cw::views
