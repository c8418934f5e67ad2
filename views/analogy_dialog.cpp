#include "views/analogy_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

namespace cw::views {
namespace {

/** The first curve whose name ends with `suffix`, or `fallback`. */
int named(const core::CurveLibrary& lib, const std::string& suffix, int fallback) {
  for (int i = 0; i < lib.size(); ++i) {
    const std::string& n = lib.curves[static_cast<std::size_t>(i)].name;
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) return i;
  }
  return fallback;
}

}  // namespace

AnalogyDialog::AnalogyDialog(const core::CurveLibrary& library, int current, QWidget* parent)
    : QDialog(parent), library_(library) {
  setWindowTitle(tr("Curve Analogy"));
  setObjectName("analogyDialog");
  auto* form = new QFormLayout(this);
  auto* intro = new QLabel(tr("A' is A changed point for point (as many control points). B becomes B', "
                              "changed as A became A', added to the library."), this);
  intro->setWordWrap(true);
  form->addRow(intro);
  problem_ = new QLabel(this);  // before the choices, whose changes it reports
  problem_->setObjectName("analogyProblem");
  problem_->setWordWrap(true);
  a_ = new QComboBox(this);
  aPrime_ = new QComboBox(this);
  b_ = new QComboBox(this);
  for (auto [combo, name] : {std::pair{a_, "analogyA"}, std::pair{aPrime_, "analogyAPrime"}, std::pair{b_, "analogyB"}}) {
    combo->setObjectName(name);
    for (const core::LibraryCurve& c : library.curves) combo->addItem(QString::fromStdString(c.name));
    connect(combo, &QComboBox::currentIndexChanged, this, &AnalogyDialog::checkChoice);
  }
  a_->setCurrentIndex(named(library, " A", 0));
  aPrime_->setCurrentIndex(named(library, " A'", std::min(1, library.size() - 1)));
  b_->setCurrentIndex(std::max(0, current));
  form->addRow(tr("Example A"), a_);
  form->addRow(tr("Example A'"), aPrime_);
  form->addRow(tr("Curve B"), b_);
  spacing_ = new QDoubleSpinBox(this);
  spacing_->setObjectName("analogySpacing");
  spacing_->setRange(0, 1e4);
  spacing_->setDecimals(4);
  spacing_->setSpecialValueText(tr("Auto (1% of A)"));
  spacing_->setToolTip(tr("Sample spacing: about a quarter of the example's feature size"));
  width_ = new QSpinBox(this);
  width_->setRange(1, 50);
  width_->setValue(core::AnalogyOptions{}.halfWidth);
  width_->setToolTip(tr("Neighbourhood half width, in samples"));
  kappa_ = new QDoubleSpinBox(this);
  kappa_->setRange(0, 100);
  kappa_->setValue(core::AnalogyOptions{}.kappa);
  kappa_->setToolTip(tr("Coherence: larger values copy longer runs of the example"));
  form->addRow(tr("Spacing"), spacing_);
  form->addRow(tr("Half width"), width_);
  form->addRow(tr("Coherence"), kappa_);
  form->addRow(problem_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Make B'"));
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
  checkChoice();
}

int AnalogyDialog::exampleA() const { return a_->currentIndex(); }
int AnalogyDialog::exampleAPrime() const { return aPrime_->currentIndex(); }
int AnalogyDialog::target() const { return b_->currentIndex(); }

core::AnalogyOptions AnalogyDialog::options() const {
  core::AnalogyOptions o;
  o.spacing = spacing_->value();
  o.halfWidth = width_->value();
  o.kappa = kappa_->value();
  return o;
}

void AnalogyDialog::checkChoice() {
  // A mismatch is said at once, before the designer presses the button.
  QString problem;
  const int a = exampleA(), ap = exampleAPrime();
  if (a >= 0 && ap >= 0 && library_.curves[static_cast<std::size_t>(a)].controlPoints.size() !=
                               library_.curves[static_cast<std::size_t>(ap)].controlPoints.size())
    problem = tr("A and A' have different numbers of control points (%1 and %2).")
                  .arg(library_.curves[static_cast<std::size_t>(a)].controlPoints.size())
                  .arg(library_.curves[static_cast<std::size_t>(ap)].controlPoints.size());
  problem_->setText(problem);
}

}  // namespace cw::views
