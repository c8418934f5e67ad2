#include "views/analysis_comparison.h"

#include "views/plot_widget.h"
#include "views/surface_view.h"

#include <QDialogButtonBox>
#include <QHBoxLayout>
#include <QKeySequence>
#include <QShortcut>
#include <QLabel>
#include <QVBoxLayout>

namespace cw::views {

namespace {

QString change(double a, double b) {
  if (a == 0) return QStringLiteral("-");
  return QStringLiteral("%1%2%").arg(b >= a ? "+" : "").arg(100.0 * (b - a) / a, 0, 'f', 1);
}

}  // namespace

AnalysisComparison::AnalysisComparison(QWidget* parent) : QWidget(parent) {
  setWindowTitle(tr("Before / After"));
  auto* layout = new QVBoxLayout(this);
  auto* views = new QHBoxLayout;
  a_ = new SurfaceView(this);
  a_->setObjectName("comparisonViewA");
  b_ = new SurfaceView(this);
  b_->setObjectName("comparisonViewB");
  captionA_ = new QLabel(this);
  captionA_->setObjectName("comparisonCaptionA");
  captionB_ = new QLabel(this);
  captionB_->setObjectName("comparisonCaptionB");
  const std::pair<SurfaceView*, QLabel*> sides[2] = {{a_, captionA_}, {b_, captionB_}};
  for (const auto& [view, caption] : sides) {
    view->setMinimumSize(320, 320);
    caption->setAlignment(Qt::AlignCenter);
    caption->setStyleSheet(QStringLiteral("font-weight: bold; padding: 2px"));
    auto* column = new QVBoxLayout;
    column->addWidget(caption);
    column->addWidget(view, 1);
    views->addLayout(column);
  }
  layout->addLayout(views, 3);
  // Linked cameras: whichever view the designer turns, the other follows.
  connect(a_, &SurfaceView::cameraChanged, this, [this] { b_->setCamera(a_->camera()); });
  connect(b_, &SurfaceView::cameraChanged, this, [this] { a_->setCamera(b_->camera()); });
  auto* bottom = new QHBoxLayout;
  summary_ = new QLabel(this);
  summary_->setObjectName("comparisonSummary");
  summary_->setTextFormat(Qt::RichText);
  bottom->addWidget(summary_);
  histogram_ = new PlotWidget(this);
  histogram_->setObjectName("comparisonHistogram");
  histogram_->setTitle(tr("Virtual edges by score"));
  histogram_->setAxisLabels(tr("score"), tr("edges"));
  // Most edges score near zero: a linear count axis would show one bar and hide the tail.
  histogram_->setLogY(true);
  bottom->addWidget(histogram_, 1);
  layout->addLayout(bottom, 1);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  buttons->setObjectName("comparisonButtons");
  connect(buttons, &QDialogButtonBox::rejected, this, &QWidget::close);
  layout->addWidget(buttons);
  auto* escape = new QShortcut(QKeySequence(Qt::Key_Escape), this);
  escape->setContext(Qt::WidgetWithChildrenShortcut);
  connect(escape, &QShortcut::activated, this, &QWidget::close);
  resize(1200, 800);
}

void AnalysisComparison::setSurface(std::shared_ptr<const core::LimitSurface> surface, int subdivisionLevel) {
  a_->setSurface(surface, subdivisionLevel);
  b_->setSurface(surface, subdivisionLevel);
}

void AnalysisComparison::setSides(const ComparisonSide& a, const ComparisonSide& b, double colourMax,
                                  double histogramUpper) {
  captionA_->setText(a.caption);
  captionB_->setText(b.caption);
  a_->setNetwork(a.network);
  b_->setNetwork(b.network);
  a_->setVirtualEdges(a.segments, 0.0, colourMax);
  b_->setVirtualEdges(b.segments, 0.0, colourMax);
  b_->setCamera(a_->camera());
  summary_->setText(tr("<table cellpadding='3'><tr><th></th><th>A (before)</th><th>B (after)</th><th>change</th></tr>"
                       "<tr><td>peak score</td><td>%1</td><td>%2</td><td>%3</td></tr>"
                       "<tr><td>mean of edge peaks</td><td>%4</td><td>%5</td><td>%6</td></tr></table>")
                        .arg(a.peak, 0, 'g', 4)
                        .arg(b.peak, 0, 'g', 4)
                        .arg(change(a.peak, b.peak))
                        .arg(a.meanPeak, 0, 'g', 4)
                        .arg(b.meanPeak, 0, 'g', 4)
                        .arg(change(a.meanPeak, b.meanPeak)));
  std::vector<PlotWidget::Series> series;
  // A as translucent bars behind, B as a line over them: both stay readable where they overlap.
  const QColor colours[2] = {QColor(120, 120, 130, 140), QColor(40, 110, 200)};
  const PlotWidget::Style styles[2] = {PlotWidget::Style::Bars, PlotWidget::Style::Line};
  const ComparisonSide* sides[2] = {&a, &b};
  for (int s = 0; s < 2; ++s) {
    PlotWidget::Series h;
    h.name = s == 0 ? tr("A") : tr("B");
    h.color = colours[s];
    h.style = styles[s];
    const std::size_t n = sides[s]->histogram.size();
    for (std::size_t i = 0; i < n; ++i) {
      h.x.push_back((static_cast<double>(i) + 0.5) * histogramUpper / static_cast<double>(n));
      h.y.push_back(sides[s]->histogram[i]);
    }
    series.push_back(std::move(h));
  }
  histogram_->setSeries(std::move(series));
}

}  // namespace cw::views
