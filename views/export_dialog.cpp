#include "views/export_dialog.h"

#include "views/length_field.h"

#include "views/file_locations.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace cw::views {
namespace {

struct Format {
  const char* name;
  const char* suffix;
};
constexpr Format kFormats[] = {{"STL (binary)", "stl"}, {"3MF", "3mf"}, {"OBJ", "obj"}, {"PLY (binary)", "ply"}};

struct Resolution {
  const char* name;
  double voxelsPerRadius;
};
constexpr Resolution kResolutions[] = {
    {"Draft (voxel = radius / 3)", 3.0}, {"Standard (radius / 5)", 5.0}, {"Fine (radius / 8)", 8.0}};

}  // namespace

ExportDialog::ExportDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Export for Printing"));
  setObjectName("exportDialog");
  auto* form = new QFormLayout;
  path_ = new QLineEdit(this);
  path_->setObjectName("exportPath");
  auto* browse = new QPushButton(tr("Browse..."), this);
  connect(browse, &QPushButton::clicked, this, &ExportDialog::browse);
  auto* fileRow = new QHBoxLayout;
  fileRow->addWidget(path_, 1);
  fileRow->addWidget(browse);
  form->addRow(tr("File"), fileRow);
  format_ = new QComboBox(this);
  format_->setObjectName("exportFormat");
  for (const Format& f : kFormats) format_->addItem(tr(f.name), QString::fromLatin1(f.suffix));
  connect(format_, &QComboBox::currentIndexChanged, this, &ExportDialog::followFormat);
  form->addRow(tr("Format"), format_);
  size_ = makeLengthField(this, "exportSize", 1.0, 2000.0, 1, tr("The surface's bounding-box diagonal when printed"));
  form->addRow(tr("Printed size"), size_);
  radius_ = makeLengthField(this, "exportRadius", 0.01, 100.0, 3, tr("Radius of the printed rods"));
  form->addRow(tr("Rod radius"), radius_);
  resolution_ = new QComboBox(this);
  resolution_->setObjectName("exportResolution");
  for (const Resolution& r : kResolutions) resolution_->addItem(tr(r.name), r.voxelsPerRadius);
  resolution_->setToolTip(tr("Finer voxels follow the tubes more closely and make more triangles"));
  form->addRow(tr("Resolution"), resolution_);
  minFeature_ = makeLengthField(this, "exportMinFeature", 0.0, 20.0, 2, tr("The printer's smallest feature: thinner rods are warned about"));
  form->addRow(tr("Minimum feature"), minFeature_);
  gap_ = makeLengthField(this, "exportGap", 0.0, 20.0, 2, tr("Unconnected tubes closer than this fuse or bridge: they are listed"));
  form->addRow(tr("Near-miss gap"), gap_);
  mainPart_ = new QCheckBox(tr("Main part only (leave loose parts out)"), this);
  mainPart_->setObjectName("exportMainPartOnly");
  form->addRow(QString(), mainPart_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Export"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
  setSettings({});
}

void ExportDialog::setSettings(const ExportSettings& s) {
  path_->setText(s.path);
  const QString suffix = QFileInfo(s.path).suffix().toLower();
  const int f = format_->findData(suffix);
  if (f >= 0) {
    const QSignalBlocker block(format_);
    format_->setCurrentIndex(f);
  }
  size_->setValue(s.sizeMm);
  radius_->setValue(s.rodRadiusMm);
  const int r = resolution_->findData(s.voxelsPerRadius);
  resolution_->setCurrentIndex(r >= 0 ? r : 1);
  minFeature_->setValue(s.minFeatureMm);
  gap_->setValue(s.gapMm);
  mainPart_->setChecked(s.mainPartOnly);
}

ExportSettings ExportDialog::settings() const {
  ExportSettings s;
  s.path = path_->text();
  s.sizeMm = size_->value();
  s.rodRadiusMm = radius_->value();
  s.voxelsPerRadius = resolution_->currentData().toDouble();
  s.minFeatureMm = minFeature_->value();
  s.gapMm = gap_->value();
  s.mainPartOnly = mainPart_->isChecked();
  return s;
}

void ExportDialog::followFormat() {
  // The file name follows the chosen format, so the two never disagree.
  const QString suffix = format_->currentData().toString();
  QString p = path_->text();
  const QFileInfo info(p);
  if (p.isEmpty()) return;
  p = info.path() + "/" + info.completeBaseName() + "." + suffix;
  path_->setText(p);
}

void ExportDialog::browse() {
  const QString suffix = format_->currentData().toString();
  const QString start = QFileInfo(path_->text()).isAbsolute() ? path_->text() : inDialogDirectory(path_->text());
  const QString p = QFileDialog::getSaveFileName(this, tr("Export for Printing"), start,
                                                 tr("%1 (*.%2)").arg(format_->currentText(), suffix));
  if (p.isEmpty()) return;
  rememberDialogChoice(p);
  path_->setText(QFileInfo(p).suffix().isEmpty() ? p + "." + suffix : p);
  const int f = format_->findData(QFileInfo(path_->text()).suffix().toLower());
  if (f >= 0) {
    const QSignalBlocker block(format_);
    format_->setCurrentIndex(f);
  }
}

}  // namespace cw::views
