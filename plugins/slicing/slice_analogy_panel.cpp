#include "plugins/slicing/slice_analogy_panel.h"

#include "commands/document.h"
#include "core/analogy/library_analogy.h"
#include "core/util/input_error.h"
#include "plugins/slicing/slice_analogy_mode.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

namespace cw::plugins {
namespace {

constexpr int kMaxPlanes = 200;
constexpr int kMaxLevel = 4;

}  // namespace

SliceAnalogyPanel::SliceAnalogyPanel(SliceAnalogyMode& mode, QWidget* parent) : QWidget(parent), mode_(mode) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(buildSlicesBox());
  layout->addWidget(buildExampleBox());
  layout->addWidget(buildRegionBox());
  layout->addWidget(buildRunBox());
  layout->addStretch(1);
  connect(&mode_, &SliceAnalogyMode::stateChanged, this, &SliceAnalogyPanel::refresh);
  connect(&mode_, &SliceAnalogyMode::progressed, this, [this](double f) { progress_->setValue(static_cast<int>(100 * f)); });
  refresh();
}

SliceAnalogyPanel::FamilyRow SliceAnalogyPanel::familyRow(const QString& prefix, bool optional) {
  FamilyRow r;
  if (optional) {
    r.enabled = new QCheckBox(tr("Second family"), this);
    r.enabled->setObjectName(prefix);
    connect(r.enabled, &QCheckBox::toggled, this, &SliceAnalogyPanel::storeSettings);
  }
  r.kind = new QComboBox(this);
  r.kind->setObjectName(prefix + "Kind");
  r.kind->addItems({tr("Parallel planes"), tr("Rotating planes"), tr("Silhouette")});
  r.axis = new QComboBox(this);
  r.axis->setObjectName(prefix + "Axis");
  r.axis->addItems({"X", "Y", "Z"});
  r.axis->setToolTip(tr("The planes' normal, the axis they turn about, or the view direction"));
  r.count = new QSpinBox(this);
  r.count->setObjectName(prefix + "Count");
  r.count->setRange(1, kMaxPlanes);
  r.count->setToolTip(tr("Number of planes"));
  connect(r.kind, &QComboBox::currentIndexChanged, this, &SliceAnalogyPanel::storeSettings);
  connect(r.axis, &QComboBox::currentIndexChanged, this, &SliceAnalogyPanel::storeSettings);
  connect(r.count, &QSpinBox::valueChanged, this, &SliceAnalogyPanel::storeSettings);
  return r;
}

QWidget* SliceAnalogyPanel::buildSlicesBox() {
  auto* box = new QGroupBox(tr("Slices"), this);
  auto* form = new QFormLayout(box);
  first_ = familyRow("sliceFamily1", false);
  second_ = familyRow("sliceFamily2", true);
  for (FamilyRow* r : {&first_, &second_}) {
    auto* row = new QHBoxLayout;
    row->addWidget(r->kind, 2);
    row->addWidget(r->axis);
    row->addWidget(r->count);
    if (r->enabled) form->addRow(r->enabled);
    form->addRow(r == &first_ ? tr("Family") : tr("Family 2"), row);
  }
  level_ = new QSpinBox(box);
  level_->setObjectName("sliceLevel");
  level_->setRange(0, kMaxLevel);
  level_->setToolTip(tr("Loop refinements before slicing: more vertices for the new shape to move"));
  connect(level_, &QSpinBox::valueChanged, this, &SliceAnalogyPanel::storeSettings);
  form->addRow(tr("Refine"), level_);
  return box;
}

QWidget* SliceAnalogyPanel::buildExampleBox() {
  auto* box = new QGroupBox(tr("Example pair"), this);
  auto* form = new QFormLayout(box);
  exampleA_ = new QComboBox(box);
  exampleA_->setObjectName("sliceExampleA");
  exampleAPrime_ = new QComboBox(box);
  exampleAPrime_->setObjectName("sliceExampleAPrime");
  for (QComboBox* c : {exampleA_, exampleAPrime_}) connect(c, &QComboBox::currentIndexChanged, this, &SliceAnalogyPanel::storeSettings);
  auto* add = new QToolButton(box);
  add->setObjectName("sliceAddExample");
  add->setText(tr("Add Shipped Pair"));
  add->setPopupMode(QToolButton::InstantPopup);
  auto* menu = new QMenu(add);
  for (const std::string& name : core::analogyExampleNames()) {
    const QString n = QString::fromStdString(name);
    QAction* a = menu->addAction(n, this, [this, n] { mode_.addShippedExample(n); });
    a->setObjectName("example:" + n);
  }
  add->setMenu(menu);
  form->addRow(tr("A"), exampleA_);
  form->addRow(tr("A'"), exampleAPrime_);
  form->addRow(add);
  length_ = new QDoubleSpinBox(box);
  length_->setObjectName("sliceExampleLength");
  length_->setRange(0, 1e6);
  length_->setDecimals(3);
  length_->setSpecialValueText(tr("Auto"));
  length_->setToolTip(tr("A's length on the surface (Auto: a quarter of the surface's size)"));
  radius_ = new QDoubleSpinBox(box);
  radius_->setObjectName("sliceRadius");
  radius_->setRange(0, 1e6);
  radius_->setDecimals(3);
  radius_->setSpecialValueText(tr("Auto"));
  radius_->setToolTip(tr("How far each slice moves the surface (Auto: half the plane spacing); nothing moves beyond 3 times it"));
  keepSide_ = new QCheckBox(tr("Keep bumps on the outside"), box);
  keepSide_->setObjectName("sliceKeepSide");
  for (QDoubleSpinBox* s : {length_, radius_}) connect(s, &QDoubleSpinBox::valueChanged, this, &SliceAnalogyPanel::storeSettings);
  connect(keepSide_, &QCheckBox::toggled, this, &SliceAnalogyPanel::storeSettings);
  form->addRow(tr("Example length"), length_);
  form->addRow(tr("Radius"), radius_);
  form->addRow(keepSide_);
  return box;
}

QWidget* SliceAnalogyPanel::buildRegionBox() {
  auto* box = new QGroupBox(tr("Region"), this);
  auto* form = new QFormLayout(box);
  paint_ = new QToolButton(box);
  paint_->setObjectName("slicePaint");
  paint_->setText(tr("Paint"));
  paint_->setToolTip(tr("Paint where the surface may change (without a region: everywhere)"));
  erase_ = new QToolButton(box);
  erase_->setObjectName("sliceErase");
  erase_->setText(tr("Erase"));
  for (QToolButton* b : {paint_, erase_}) b->setCheckable(true);
  auto* clear = new QToolButton(box);
  clear->setObjectName("sliceClearRegion");
  clear->setText(tr("Clear"));
  connect(paint_, &QToolButton::toggled, this, [this](bool on) {
    if (loading_) return;
    mode_.setRegionTool(on ? SliceAnalogyMode::RegionTool::Paint : SliceAnalogyMode::RegionTool::None);
    refresh();
  });
  connect(erase_, &QToolButton::toggled, this, [this](bool on) {
    if (loading_) return;
    mode_.setRegionTool(on ? SliceAnalogyMode::RegionTool::Erase : SliceAnalogyMode::RegionTool::None);
    refresh();
  });
  connect(clear, &QToolButton::clicked, this, [this] { mode_.clearRegion(); });
  auto* row = new QHBoxLayout;
  for (QToolButton* b : {paint_, erase_, clear}) row->addWidget(b);
  row->addStretch(1);
  form->addRow(row);
  brush_ = new QDoubleSpinBox(box);
  brush_->setObjectName("sliceBrushRadius");
  brush_->setRange(0, 1e6);
  brush_->setDecimals(3);
  brush_->setSpecialValueText(tr("Auto"));
  connect(brush_, &QDoubleSpinBox::valueChanged, this, [this](double r) {
    if (!loading_) mode_.setBrushRadius(r);
  });
  form->addRow(tr("Brush radius"), brush_);
  return box;
}

QWidget* SliceAnalogyPanel::buildRunBox() {
  auto* box = new QWidget(this);
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* row = new QHBoxLayout;
  preview_ = new QPushButton(tr("Preview"), box);
  preview_->setObjectName("slicePreview");
  preview_->setToolTip(tr("Slice, filter and reshape on a worker; the slices before and after are drawn"));
  apply_ = new QPushButton(tr("Apply"), box);
  apply_->setObjectName("sliceApply");
  apply_->setToolTip(tr("Make the reshaped surface the base surface (one undo step; curves kept by closest point)"));
  cancel_ = new QPushButton(tr("Cancel"), box);
  cancel_->setObjectName("sliceCancel");
  for (QPushButton* b : {preview_, apply_, cancel_}) row->addWidget(b);
  layout->addLayout(row);
  progress_ = new QProgressBar(box);
  progress_->setObjectName("sliceProgress");
  progress_->setRange(0, 100);
  layout->addWidget(progress_);
  summary_ = new QLabel(box);
  summary_->setObjectName("sliceSummary");
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  connect(preview_, &QPushButton::clicked, this, [this] { mode_.preview(); });
  connect(apply_, &QPushButton::clicked, this, [this] { mode_.apply(); });
  connect(cancel_, &QPushButton::clicked, this, [this] { mode_.cancel(); });
  return box;
}

void SliceAnalogyPanel::refreshLibrary() {
  const core::CurveLibrary* lib = mode_.library();
  const SliceAnalogyMode::Settings& s = mode_.settings();
  for (QComboBox* c : {exampleA_, exampleAPrime_}) {
    c->clear();
    c->addItem(tr("(choose a curve)"));
    if (lib)
      for (const core::LibraryCurve& curve : lib->curves) c->addItem(QString::fromStdString(curve.name));
  }
  exampleA_->setCurrentIndex(std::max(0, s.exampleA + 1));
  exampleAPrime_->setCurrentIndex(std::max(0, s.exampleAPrime + 1));
}

void SliceAnalogyPanel::refresh() {
  loading_ = true;
  const SliceAnalogyMode::Settings& s = mode_.settings();
  for (auto [row, f] : {std::pair{&first_, &s.first}, std::pair{&second_, &s.second}}) {
    if (row->enabled) row->enabled->setChecked(f->enabled);
    row->kind->setCurrentIndex(static_cast<int>(f->kind));
    row->axis->setCurrentIndex(f->axis);
    row->count->setValue(f->count);
    row->count->setEnabled(f->kind != core::SliceFamilyKind::Silhouette);
    for (QWidget* w : {static_cast<QWidget*>(row->kind), static_cast<QWidget*>(row->axis), static_cast<QWidget*>(row->count)})
      if (row->enabled) w->setEnabled(f->enabled && (w != row->count || f->kind != core::SliceFamilyKind::Silhouette));
  }
  level_->setValue(s.level);
  refreshLibrary();
  length_->setValue(s.exampleLength);
  radius_->setValue(s.radius);
  keepSide_->setChecked(s.keepSide);
  paint_->setChecked(mode_.regionTool() == SliceAnalogyMode::RegionTool::Paint);
  erase_->setChecked(mode_.regionTool() == SliceAnalogyMode::RegionTool::Erase);
  brush_->setValue(mode_.brushRadius());
  preview_->setEnabled(!mode_.busy());
  apply_->setEnabled(!mode_.busy());
  cancel_->setEnabled(mode_.busy());
  if (!mode_.busy()) progress_->setValue(mode_.hasPreview() ? 100 : 0);
  summary_->setText(mode_.busy() ? tr("Working...") : mode_.summary());
  loading_ = false;
}

void SliceAnalogyPanel::storeSettings() {
  if (loading_) return;
  SliceAnalogyMode::Settings s = mode_.settings();
  for (auto [row, f] : {std::pair{&first_, &s.first}, std::pair{&second_, &s.second}}) {
    if (row->enabled) f->enabled = row->enabled->isChecked();
    f->kind = static_cast<core::SliceFamilyKind>(row->kind->currentIndex());
    f->axis = row->axis->currentIndex();
    f->count = row->count->value();
  }
  s.level = level_->value();
  s.exampleA = exampleA_->currentIndex() - 1;
  s.exampleAPrime = exampleAPrime_->currentIndex() - 1;
  s.exampleLength = length_->value();
  s.radius = radius_->value();
  s.keepSide = keepSide_->isChecked();
  mode_.setSettings(s);
}

}  // namespace cw::plugins
