#include "views/curve_library_dock.h"

#include "core/analogy/library_analogy.h"
#include "views/analogy_dialog.h"

#include "views/file_locations.h"

#include "core/library/presets.h"
#include "views/curve_canvas.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QPainter>
#include <QPainterPath>
#include <QSpinBox>
#include <QSplitter>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>

namespace cw::views {

QIcon curveThumbnail(const core::LibraryCurve& curve, int size) {
  QPixmap pix(size, size);
  pix.fill(Qt::transparent);
  if (!curve.isComplete()) return QIcon(pix);
  const core::SplineShape shape(curve);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= shape.segmentCount() * 12; ++i) pts.push_back(shape.point(i / 12.0));
  Eigen::Vector2d lo = pts.front(), hi = lo;
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-9);
  const double s = (size - 6) / extent;
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  QPainterPath path;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const QPointF q(size / 2.0 + (pts[i].x() - c.x()) * s, size / 2.0 - (pts[i].y() - c.y()) * s);
    if (i == 0) path.moveTo(q);
    else path.lineTo(q);
  }
  QPainter painter(&pix);
  painter.setRenderHint(QPainter::Antialiasing, true);
  painter.setPen(QPen(QColor(30, 60, 140), 1.6));
  painter.drawPath(path);
  return QIcon(pix);
}

namespace {

QToolButton* toolButton(const QString& text, const QString& tip, const QString& name, QWidget* parent) {
  auto* b = new QToolButton(parent);
  b->setText(text);
  b->setToolTip(tip);
  b->setObjectName(name);
  b->setAutoRaise(true);
  return b;
}

}  // namespace

QWidget* CurveLibraryDock::buildEditor(QWidget* parent) {
  auto* editor = new QWidget(parent);
  auto* editorLayout = new QVBoxLayout(editor);
  editorLayout->setContentsMargins(0, 0, 0, 0);
  editorLayout->setSpacing(2);
  auto* settings = new QHBoxLayout;
  closed_ = new QCheckBox(tr("Closed"), editor);
  closed_->setObjectName("curveClosed");
  spline_ = new QComboBox(editor);
  spline_->setObjectName("curveSplineType");
  spline_->addItem(tr("Catmull-Rom"), static_cast<int>(core::SplineType::CatmullRom));
  spline_->addItem(tr("B-spline"), static_cast<int>(core::SplineType::BSpline));
  spline_->setToolTip(tr("Centripetal Catmull-Rom passes through its points; a uniform cubic B-spline is smoother"));
  samples_ = new QSpinBox(editor);
  samples_->setObjectName("curveSampleCount");
  samples_->setRange(core::kMinSampleCount, core::kMaxSampleCount);
  samples_->setToolTip(tr("Vertices of the rest state the solver uses (a circle: 39)"));
  samples_->setKeyboardTracking(false);
  settings->addWidget(closed_);
  settings->addWidget(spline_);
  settings->addWidget(new QLabel(tr("Samples"), editor));
  settings->addWidget(samples_);
  settings->addStretch(1);
  editorLayout->addLayout(settings);

  auto* viewRow = new QHBoxLayout;
  auto* grid = new QCheckBox(tr("Grid"), editor);
  grid->setObjectName("canvasGrid");
  grid->setChecked(true);
  auto* snap = new QCheckBox(tr("Snap"), editor);
  snap->setObjectName("canvasSnap");
  auto* comb = new QCheckBox(tr("Comb"), editor);
  comb->setObjectName("canvasComb");
  comb->setChecked(true);
  comb->setToolTip(tr("Curvature comb: tooth length is the curvature"));
  auto* fit = toolButton(tr("Fit"), tr("Fit the curve to the view (F)"), "canvasFit", editor);
  viewRow->addWidget(grid);
  viewRow->addWidget(snap);
  viewRow->addWidget(comb);
  viewRow->addStretch(1);
  viewRow->addWidget(fit);
  editorLayout->addLayout(viewRow);

  canvas_ = new CurveCanvas(editor);
  editorLayout->addWidget(canvas_, 1);

  connect(grid, &QCheckBox::toggled, canvas_, &CurveCanvas::setGridVisible);
  connect(snap, &QCheckBox::toggled, canvas_, &CurveCanvas::setSnapToGrid);
  connect(comb, &QCheckBox::toggled, canvas_, &CurveCanvas::setCombVisible);
  connect(fit, &QToolButton::clicked, canvas_, &CurveCanvas::fitToView);
  connect(canvas_, &CurveCanvas::controlPointAdded, this, &CurveLibraryDock::controlPointAdded);
  connect(canvas_, &CurveCanvas::controlPointInserted, this, &CurveLibraryDock::controlPointInserted);
  connect(canvas_, &CurveCanvas::controlPointMoved, this, &CurveLibraryDock::controlPointMoved);
  connect(canvas_, &CurveCanvas::controlPointDeleted, this, &CurveLibraryDock::controlPointDeleted);
  return editor;
}

CurveLibraryDock::CurveLibraryDock(QWidget* parent) : QWidget(parent) {
  setObjectName("curveLibraryDockContent");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);
  buildToolbar(layout);

  auto* splitter = new QSplitter(Qt::Vertical, this);
  list_ = new QListWidget(splitter);
  list_->setObjectName("curveList");
  list_->setIconSize(QSize(40, 40));
  list_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  list_->setMinimumHeight(100);

  QWidget* editor = buildEditor(splitter);
  splitter->addWidget(list_);
  splitter->addWidget(editor);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 3);
  splitter->setSizes({170, 480});
  layout->addWidget(splitter, 1);

  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (updating_) return;
    showCurrent();
    emit currentCurveChanged(row);
  });
  connect(list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    if (updating_) return;
    const int row = list_->row(item);
    if (row < 0 || row >= library_.size()) return;
    const QString name = item->text();
    // Show the document's name until the document says otherwise (a refused rename stays old).
    updating_ = true;
    item->setText(QString::fromStdString(library_.curves[static_cast<std::size_t>(row)].name));
    updating_ = false;
    if (name != item->text()) emit renameRequested(row, name);
  });
  connect(closed_, &QCheckBox::toggled, this, [this](bool on) {
    if (!updating_ && currentCurve() >= 0) emit closedToggled(currentCurve(), on);
  });
  connect(spline_, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (!updating_ && currentCurve() >= 0)
      emit splineTypeChanged(currentCurve(), static_cast<core::SplineType>(spline_->itemData(i).toInt()));
  });
  connect(samples_, &QSpinBox::valueChanged, this, [this](int n) {
    if (!updating_ && currentCurve() >= 0) emit sampleCountChanged(currentCurve(), n);
  });
  showCurrent();
}

QToolButton* CurveLibraryDock::buildAddButton() {
  auto* add = toolButton(tr("Add"), tr("Add a curve: empty, or from a preset"), "curveAdd", this);
  add->setPopupMode(QToolButton::InstantPopup);
  auto* addMenu = new QMenu(add);
  addMenu->setObjectName("curveAddMenu");
  addMenu->addAction(tr("New Empty Curve"), this, [this] { emit newCurveRequested(); });
  addMenu->addSeparator();
  for (const auto& name : core::presetNames()) {
    const QString n = QString::fromStdString(name);
    QAction* a = addMenu->addAction(curveThumbnail(core::makePreset(name), 24), n, this,
                                    [this, n] { emit presetRequested(n); });
    a->setObjectName("preset:" + n);
  }
  addMenu->addSeparator();
  for (const auto& name : core::analogyExampleNames()) {
    const QString n = QString::fromStdString(name);
    QAction* a = addMenu->addAction(tr("Example Pair: %1").arg(n), this, [this, n] { emit analogyExampleRequested(n); });
    a->setObjectName("analogyExample:" + n);
  }
  add->setMenu(addMenu);
  return add;
}

QToolButton* CurveLibraryDock::buildAnalogyButton() {
  auto* analogy = toolButton(tr("Analogy"), tr("Make a curve changed as an example pair A, A' shows (Curve Analogies)"),
                             "curveAnalogy", this);
  connect(analogy, &QToolButton::clicked, this, [this] {
    if (library_.size() < 1) return;
    AnalogyDialog dialog(library_, currentCurve(), this);
    if (dialog.exec() == QDialog::Accepted)
      emit analogyRequested(dialog.exampleA(), dialog.exampleAPrime(), dialog.target(), dialog.options());
  });
  return analogy;
}

void CurveLibraryDock::buildToolbar(QVBoxLayout* layout) {
  auto* row = new QHBoxLayout;
  row->setSpacing(1);
  QToolButton* add = buildAddButton();
  QToolButton* analogy = buildAnalogyButton();
  duplicate_ = toolButton(tr("Duplicate"), tr("Duplicate the selected curve"), "curveDuplicate", this);
  rename_ = toolButton(tr("Rename"), tr("Rename the selected curve (F2)"), "curveRename", this);
  delete_ = toolButton(tr("Delete"), tr("Delete the selected curve"), "curveDelete", this);
  up_ = toolButton(QStringLiteral("\u2191"), tr("Move the selected curve up"), "curveUp", this);
  down_ = toolButton(QStringLiteral("\u2193"), tr("Move the selected curve down"), "curveDown", this);
  auto* io = toolButton(tr("File"), tr("Import and export curves"), "curveFile", this);
  io->setPopupMode(QToolButton::InstantPopup);
  auto* ioMenu = new QMenu(io);
  ioMenu->addAction(tr("Import SVG..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Import SVG"), dialogDirectory(), tr("SVG files (*.svg)"));
    rememberDialogChoice(p);
    if (!p.isEmpty()) emit importSvgRequested(p);
  });
  ioMenu->addAction(tr("Import Library..."), this, [this] {
    const QString p =
        QFileDialog::getOpenFileName(this, tr("Import Library"), dialogDirectory(), tr("Curve libraries (*.cwlib)"));
    rememberDialogChoice(p);
    if (!p.isEmpty()) emit importLibraryRequested(p);
  });
  ioMenu->addSeparator();
  QAction* exportSvg = ioMenu->addAction(tr("Export Curve as SVG..."), this, [this] {
    if (currentCurve() < 0) return;
    QString p = QFileDialog::getSaveFileName(
        this, tr("Export Curve"),
        inDialogDirectory(QString::fromStdString(library_.curves[static_cast<std::size_t>(currentCurve())].name) + ".svg"),
        tr("SVG files (*.svg)"));
    if (p.isEmpty()) return;
    rememberDialogChoice(p);
    if (!p.endsWith(".svg", Qt::CaseInsensitive)) p += ".svg";
    emit exportSvgRequested(currentCurve(), p);
  });
  exportSvg->setObjectName("exportCurveSvg");
  ioMenu->addAction(tr("Export Library..."), this, [this] {
    QString p = QFileDialog::getSaveFileName(this, tr("Export Library"), inDialogDirectory("library.cwlib"),
                                             tr("Curve libraries (*.cwlib)"));
    if (p.isEmpty()) return;
    rememberDialogChoice(p);
    if (!p.endsWith(".cwlib", Qt::CaseInsensitive)) p += ".cwlib";
    emit exportLibraryRequested(p);
  });
  io->setMenu(ioMenu);
  for (QToolButton* b : {add, duplicate_, rename_, delete_, up_, down_, analogy}) row->addWidget(b);
  row->addStretch(1);
  row->addWidget(io);
  layout->addLayout(row);

  connect(duplicate_, &QToolButton::clicked, this, [this] {
    if (currentCurve() >= 0) emit duplicateRequested(currentCurve());
  });
  connect(rename_, &QToolButton::clicked, this, [this] {
    if (QListWidgetItem* item = list_->currentItem()) list_->editItem(item);
  });
  connect(delete_, &QToolButton::clicked, this, [this] {
    if (currentCurve() >= 0) emit deleteRequested(currentCurve());
  });
  connect(up_, &QToolButton::clicked, this, [this] {
    if (currentCurve() > 0) emit moveRequested(currentCurve(), currentCurve() - 1);
  });
  connect(down_, &QToolButton::clicked, this, [this] {
    if (currentCurve() >= 0 && currentCurve() + 1 < library_.size()) emit moveRequested(currentCurve(), currentCurve() + 1);
  });
}

void CurveLibraryDock::setLibrary(const core::CurveLibrary& library) {
  const int keep = currentCurve();
  library_ = library;
  updating_ = true;
  list_->clear();
  for (int i = 0; i < library_.size(); ++i) {
    auto* item = new QListWidgetItem(list_);
    item->setFlags(item->flags() | Qt::ItemIsEditable);
    refreshItem(i);
  }
  const int row = library_.empty() ? -1 : std::clamp(keep, 0, library_.size() - 1);
  list_->setCurrentRow(row);
  updating_ = false;
  showCurrent();
  emit currentCurveChanged(row);
}

void CurveLibraryDock::updateCurve(int index, const core::LibraryCurve& curve) {
  if (index < 0 || index >= library_.size()) return;
  library_.curves[static_cast<std::size_t>(index)] = curve;
  updating_ = true;
  refreshItem(index);
  updating_ = false;
  if (index == currentCurve()) showCurrent();
}

int CurveLibraryDock::currentCurve() const {
  const int row = list_->currentRow();
  return row >= 0 && row < library_.size() ? row : -1;
}

void CurveLibraryDock::setCurrentCurve(int index) {
  if (index >= 0 && index < library_.size()) list_->setCurrentRow(index);
}

void CurveLibraryDock::refreshItem(int index) {
  QListWidgetItem* item = list_->item(index);
  const core::LibraryCurve& c = library_.curves[static_cast<std::size_t>(index)];
  item->setText(QString::fromStdString(c.name));
  item->setIcon(curveThumbnail(c, 40));
  item->setToolTip(tr("%1: %2, %3 control points").arg(QString::fromStdString(c.name), c.closed ? tr("closed") : tr("open"))
                       .arg(c.controlPoints.size()));
}

void CurveLibraryDock::refreshSettings() {
  const int i = currentCurve();
  const bool has = i >= 0;
  for (QWidget* w : std::initializer_list<QWidget*>{closed_, spline_, samples_, duplicate_, rename_, delete_, up_, down_})
    w->setEnabled(has);
  if (!has) return;
  const core::LibraryCurve& c = library_.curves[static_cast<std::size_t>(i)];
  updating_ = true;
  closed_->setChecked(c.closed);
  spline_->setCurrentIndex(spline_->findData(static_cast<int>(c.spline)));
  samples_->setValue(c.sampleCount);
  updating_ = false;
  up_->setEnabled(i > 0);
  down_->setEnabled(i + 1 < library_.size());
}

void CurveLibraryDock::showCurrent() {
  const int i = currentCurve();
  refreshSettings();
  if (i < 0) canvas_->setCurve(-1, std::nullopt);
  else canvas_->setCurve(i, library_.curves[static_cast<std::size_t>(i)]);
}

}  // namespace cw::views
