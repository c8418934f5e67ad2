#include "views/print_panel.h"

#include "views/scrolling_content.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

namespace cw::views {

PrintPanel::PrintPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("printPanel");
  QWidget* content = scrollingContent(this);
  auto* layout = new QVBoxLayout(content);
  auto* buttons = new QHBoxLayout;
  export_ = new QPushButton(tr("Export for Printing..."), content);
  export_->setObjectName("printExport");
  cancel_ = new QPushButton(tr("Cancel"), content);
  cancel_->setObjectName("printCancel");
  buttons->addWidget(export_);
  buttons->addWidget(cancel_);
  layout->addLayout(buttons);
  progress_ = new QProgressBar(content);
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  layout->addWidget(progress_);
  status_ = new QLabel(tr("Nothing exported yet."), content);
  status_->setObjectName("printStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  showSolid_ = new QCheckBox(tr("Show the solid (instead of the network)"), content);
  showSolid_->setObjectName("printShowSolid");
  layout->addWidget(showSolid_);
  summary_ = new QLabel(content);
  summary_->setObjectName("printSummary");
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(summary_);
  layout->addWidget(new QLabel(tr("Warnings"), content));
  warnings_ = new QListWidget(content);
  warnings_->setObjectName("printWarnings");
  warnings_->setWordWrap(true);
  warnings_->setMinimumHeight(60);
  layout->addWidget(warnings_);
  layout->addWidget(new QLabel(tr("Places to look at (click to frame)"), content));
  issues_ = new QListWidget(content);
  issues_->setObjectName("printIssues");
  issues_->setMinimumHeight(100);
  layout->addWidget(issues_, 1);

  connect(export_, &QPushButton::clicked, this, &PrintPanel::exportRequested);
  connect(cancel_, &QPushButton::clicked, this, &PrintPanel::cancelRequested);
  connect(showSolid_, &QCheckBox::toggled, this, &PrintPanel::showSolidToggled);
  connect(issues_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) emit issueActivated(row);
  });
  connect(issues_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) { emit issueActivated(issues_->row(item)); });
  setRunning(false);
  clearReport();
}

void PrintPanel::setRunning(bool running) {
  running_ = running;
  export_->setEnabled(!running);
  cancel_->setEnabled(running);
  progress_->setVisible(running);
  if (running) progress_->setValue(0);
}

void PrintPanel::setProgress(double fraction) { progress_->setValue(static_cast<int>(1000 * fraction)); }

void PrintPanel::setStatus(const QString& text) { status_->setText(text); }

void PrintPanel::setReport(const PrintReportRows& rows) {
  summary_->setText(rows.summary);
  warnings_->clear();
  for (const QString& w : rows.warnings) warnings_->addItem(w);
  if (rows.warnings.empty()) warnings_->addItem(tr("None: the solid is ready to print."));
  const QSignalBlocker block(issues_);
  issues_->clear();
  for (const PrintIssueRow& r : rows.issues) issues_->addItem(r.text);
  showSolid_->setEnabled(true);
}

void PrintPanel::clearReport() {
  summary_->clear();
  warnings_->clear();
  const QSignalBlocker block(issues_);
  issues_->clear();
  const QSignalBlocker blockBox(showSolid_);
  showSolid_->setChecked(false);
  showSolid_->setEnabled(false);
}

void PrintPanel::setSolidShown(bool shown) {
  const QSignalBlocker block(showSolid_);
  showSolid_->setChecked(shown);
}

bool PrintPanel::solidShown() const { return showSolid_->isChecked(); }

}  // namespace cw::views
