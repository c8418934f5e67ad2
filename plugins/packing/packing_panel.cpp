#include "plugins/packing/packing_panel.h"

#include "commands/document.h"
#include "plugins/packing/packing_mode.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace cw::plugins {

namespace {
constexpr int kWeightRole = Qt::UserRole + 1;
constexpr int kMaxCount = 5000;

QDoubleSpinBox* lengthBox(double max, int decimals) {
  auto* b = new QDoubleSpinBox;
  b->setRange(0.0, max);
  b->setDecimals(decimals);
  return b;
}
}  // namespace

PackingPanel::PackingPanel(PackingMode& mode, QWidget* parent) : QWidget(parent), mode_(mode) {
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(buildCurvesBox());
  layout->addWidget(buildSizingBox());
  layout->addWidget(buildGrowthBox());
  layout->addStretch(1);
  connect(&mode_, &PackingMode::stateChanged, this, &PackingPanel::refresh);
  connect(&mode_, &PackingMode::seedProgress, this, [this](double f) {
    progress_->setText(tr("Seeding… %1%").arg(int(std::lround(100 * f))));
  });
  connect(&mode_, &PackingMode::growthProgress, this, [this](int it, double energy, double coverage, bool settled) {
    progress_->setText(tr("Iteration %1, energy %2, coverage %3%4")
                           .arg(it)
                           .arg(energy, 0, 'g', 5)
                           .arg(coverage, 0, 'f', 3)
                           .arg(settled ? tr(" (settled)") : QString()));
  });
  refresh();
}

QWidget* PackingPanel::buildCurvesBox() {
  auto* box = new QGroupBox(tr("Curves"));
  auto* form = new QFormLayout(box);
  mix_ = new QListWidget;
  mix_->setObjectName("packingMix");
  mix_->setToolTip(tr("Tick the library curves to pack; none ticked packs circles"));
  mix_->setMaximumHeight(120);
  weight_ = new QDoubleSpinBox;
  weight_->setObjectName("packingWeight");
  weight_->setRange(0.01, 1000.0);
  weight_->setValue(1.0);
  weight_->setToolTip(tr("The selected curve's share of the mix"));
  count_ = new QSpinBox;
  count_->setObjectName("packingCount");
  count_->setRange(1, kMaxCount);
  density_ = new QDoubleSpinBox;
  density_->setObjectName("packingDensity");
  density_->setRange(0.0, 1.0);
  density_->setSingleStep(0.1);
  density_->setSpecialValueText(tr("the count"));
  density_->setToolTip(tr("With painted sizes: this share of as many curves as fit, instead of the count"));
  coverage_ = new QDoubleSpinBox;
  coverage_->setRange(0.05, 10.0);
  coverage_->setSingleStep(0.1);
  coverage_->setToolTip(tr("Without a sizing field: the curves' flat area at their target size over the surface's"));
  seed_ = new QSpinBox;
  seed_->setObjectName("packingSeed");
  seed_->setRange(0, 1 << 30);
  orientation_ = new QComboBox;
  orientation_->addItem(tr("Random"), int(core::PackOrientation::Random));
  orientation_->addItem(tr("Fixed (world z)"), int(core::PackOrientation::Fixed));
  orientation_->addItem(tr("Principal curvature"), int(core::PackOrientation::Curvature));
  form->addRow(mix_);
  form->addRow(tr("Weight"), weight_);
  form->addRow(tr("Count"), count_);
  form->addRow(tr("Density"), density_);
  form->addRow(tr("Coverage"), coverage_);
  form->addRow(tr("Seed"), seed_);
  form->addRow(tr("Orientation"), orientation_);
  connect(mix_, &QListWidget::itemChanged, this, [this] { storeSettings(); });
  connect(mix_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (auto* item = mix_->item(row)) {
      const bool was = updating_;
      updating_ = true;
      weight_->setValue(item->data(kWeightRole).toDouble());
      updating_ = was;
    }
  });
  connect(weight_, &QDoubleSpinBox::valueChanged, this, [this](double w) {
    if (updating_) return;
    if (auto* item = mix_->currentItem()) item->setData(kWeightRole, w);
    storeSettings();
  });
  for (QSpinBox* s : {count_, seed_}) connect(s, &QSpinBox::valueChanged, this, [this] { storeSettings(); });
  for (QDoubleSpinBox* b : {coverage_, density_})
    connect(b, &QDoubleSpinBox::valueChanged, this, [this] { storeSettings(); });
  connect(orientation_, &QComboBox::currentIndexChanged, this, [this] { storeSettings(); });
  return box;
}

QWidget* PackingPanel::buildSizingBox() {
  auto* box = new QGroupBox(tr("Sizes"));
  auto* form = new QFormLayout(box);
  useSizing_ = new QCheckBox(tr("Pack to the painted sizes"));
  useSizing_->setObjectName("packingUseSizing");
  auto* tools = new QWidget;
  auto* row = new QHBoxLayout(tools);
  row->setContentsMargins(0, 0, 0, 0);
  brush_ = new QButtonGroup(this);
  const std::pair<PackingMode::Brush, QString> kinds[] = {
      {PackingMode::Brush::None, tr("Off")}, {PackingMode::Brush::Paint, tr("Paint")}, {PackingMode::Brush::Smooth, tr("Smooth")}};
  for (const auto& [kind, label] : kinds) {
    auto* b = new QRadioButton(label);
    b->setObjectName(QStringLiteral("packingBrush%1").arg(label));
    brush_->addButton(b, int(kind));
    row->addWidget(b);
  }
  radius_ = lengthBox(1e6, 4);
  radius_->setObjectName("packingBrushRadius");
  value_ = lengthBox(1e6, 4);
  value_->setObjectName("packingBrushValue");
  value_->setToolTip(tr("The size painted: a curve's radius there (of the circle of its area), in model units"));
  falloff_ = lengthBox(1.0, 2);
  falloff_->setSingleStep(0.1);
  auto* fill = new QPushButton(tr("Fill"));
  fill->setObjectName("packingFill");
  auto* clear = new QPushButton(tr("Clear"));
  auto* buttons = new QWidget;
  auto* brow = new QHBoxLayout(buttons);
  brow->setContentsMargins(0, 0, 0, 0);
  brow->addWidget(fill);
  brow->addWidget(clear);
  form->addRow(useSizing_);
  form->addRow(tr("Brush"), tools);
  form->addRow(tr("Radius"), radius_);
  form->addRow(tr("Size"), value_);
  form->addRow(tr("Falloff"), falloff_);
  form->addRow(buttons);
  connect(brush_, &QButtonGroup::idClicked, this, [this](int id) { mode_.setBrush(PackingMode::Brush(id)); });
  connect(radius_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!updating_) mode_.setBrushRadius(v);
  });
  connect(value_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!updating_) mode_.setBrushValue(v);
  });
  connect(falloff_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    if (!updating_) mode_.setBrushFalloff(v);
  });
  connect(useSizing_, &QCheckBox::toggled, this, [this] { storeSettings(); });
  connect(fill, &QPushButton::clicked, this, [this] { mode_.fillSizing(); });
  connect(clear, &QPushButton::clicked, this, [this] { mode_.clearSizing(); });
  return box;
}

QWidget* PackingPanel::buildGrowthBox() {
  auto* box = new QGroupBox(tr("Growth"));
  auto* form = new QFormLayout(box);
  until_ = new QDoubleSpinBox;
  until_->setDecimals(5);
  until_->setRange(0.0, 1.0);
  until_->setSingleStep(1e-3);
  until_->setToolTip(tr("Stop once the energy falls by less than this share of itself over 10 iterations (0: off)"));
  maxIterations_ = new QSpinBox;
  maxIterations_->setRange(1, 1000000);
  seedButton_ = new QPushButton(tr("Seed"));
  seedButton_->setObjectName("packingSeedButton");
  growButton_ = new QPushButton(tr("Grow"));
  growButton_->setObjectName("packingGrow");
  pauseButton_ = new QPushButton(tr("Pause"));
  pauseButton_->setObjectName("packingPause");
  connectButton_ = new QPushButton(tr("Connect touching curves"));
  connectButton_->setObjectName("packingConnect");
  progress_ = new QLabel;
  progress_->setObjectName("packingProgress");
  progress_->setWordWrap(true);
  auto* buttons = new QWidget;
  auto* row = new QHBoxLayout(buttons);
  row->setContentsMargins(0, 0, 0, 0);
  row->addWidget(seedButton_);
  row->addWidget(growButton_);
  row->addWidget(pauseButton_);
  form->addRow(tr("Stop at change"), until_);
  form->addRow(tr("At most"), maxIterations_);
  form->addRow(buttons);
  form->addRow(connectButton_);
  form->addRow(progress_);
  connect(until_, &QDoubleSpinBox::valueChanged, this, [this] { storeSettings(); });
  connect(maxIterations_, &QSpinBox::valueChanged, this, [this] { storeSettings(); });
  connect(seedButton_, &QPushButton::clicked, this, [this] { mode_.seed(); });
  connect(growButton_, &QPushButton::clicked, this, [this] { mode_.grow(); });
  connect(pauseButton_, &QPushButton::clicked, this, [this] {
    if (mode_.seeding()) mode_.cancelSeeding();
    else mode_.pause();
  });
  connect(connectButton_, &QPushButton::clicked, this, [this] { mode_.connectContacts(); });
  return box;
}

void PackingPanel::refreshLibrary() {
  const commands::Document* doc = mode_.document();
  const int n = doc ? doc->library().size() : 0;
  std::vector<double> weight(n, 0.0);
  for (const PackingMode::MixEntry& m : mode_.settings().mix)
    if (m.libraryIndex < n) weight[m.libraryIndex] = m.weight;
  mix_->clear();
  for (int i = 0; i < n; ++i) {
    const core::LibraryCurve& c = doc->library().curves[i];
    auto* item = new QListWidgetItem(QString::fromStdString(c.name) + (c.closed ? QString() : tr(" (open)")));
    item->setFlags(c.closed ? Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable : Qt::NoItemFlags);
    item->setCheckState(weight[i] > 0 ? Qt::Checked : Qt::Unchecked);
    item->setData(kWeightRole, weight[i] > 0 ? weight[i] : 1.0);
    mix_->addItem(item);
  }
}

void PackingPanel::refresh() {
  updating_ = true;
  const PackingMode::Settings& s = mode_.settings();
  refreshLibrary();
  count_->setValue(s.count);
  density_->setValue(s.density);
  coverage_->setValue(s.coverage);
  seed_->setValue(int(s.seed));
  orientation_->setCurrentIndex(orientation_->findData(int(s.orientation)));
  useSizing_->setChecked(s.useSizing);
  until_->setValue(s.until);
  maxIterations_->setValue(s.maxIterations);
  if (auto* b = brush_->button(int(mode_.brush()))) b->setChecked(true);
  radius_->setValue(mode_.brushRadius());
  value_->setValue(mode_.brushValue());
  falloff_->setValue(mode_.brushFalloff());
  const bool busy = mode_.seeding(), growing = mode_.growing();
  const bool hasCurves = mode_.document() && mode_.document()->network().curveCount() > 0;
  seedButton_->setEnabled(!busy && !growing && mode_.document() && !mode_.document()->mesh().empty());
  growButton_->setEnabled(!busy && !growing && hasCurves);
  growButton_->setText(mode_.paused() ? tr("Resume") : tr("Grow"));
  pauseButton_->setEnabled(growing || busy);
  pauseButton_->setText(busy ? tr("Cancel") : tr("Pause"));
  connectButton_->setEnabled(!busy && !growing && hasCurves);
  if (busy) progress_->setText(tr("Seeding…"));
  updating_ = false;
}

void PackingPanel::storeSettings() {
  if (updating_) return;
  PackingMode::Settings s = mode_.settings();
  s.count = count_->value();
  s.density = density_->value();
  s.coverage = coverage_->value();
  s.seed = std::uint64_t(seed_->value());
  s.orientation = core::PackOrientation(orientation_->currentData().toInt());
  s.useSizing = useSizing_->isChecked();
  s.until = until_->value();
  s.maxIterations = maxIterations_->value();
  s.mix.clear();
  for (int i = 0; i < mix_->count(); ++i)
    if (mix_->item(i)->checkState() == Qt::Checked) s.mix.push_back({i, mix_->item(i)->data(kWeightRole).toDouble()});
  mode_.setSettings(s);
}

}  // namespace cw::plugins
