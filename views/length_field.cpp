#include "views/length_field.h"

#include <QApplication>
#include <QLocale>
#include <QWidget>

namespace cw::views {
namespace {

constexpr double kMillimetresPerInch = 25.4;
/** Inches are 25.4 times larger: one more decimal keeps about the same resolution. */
constexpr int kExtraInchDecimals = 1;

LengthUnit gUnit = LengthUnit::Millimetre;

double perShownUnit() { return gUnit == LengthUnit::Inch ? kMillimetresPerInch : 1.0; }
int shownDecimals(int mmDecimals) { return gUnit == LengthUnit::Inch ? mmDecimals + kExtraInchDecimals : mmDecimals; }
QString unitSuffix() { return gUnit == LengthUnit::Inch ? QStringLiteral(" in") : QStringLiteral(" mm"); }

}  // namespace

LengthUnit displayedLengthUnit() { return gUnit; }

void setDisplayedLengthUnit(LengthUnit unit) {
  gUnit = unit;
  if (!qApp) return;
  for (QWidget* w : QApplication::allWidgets())
    if (auto* field = qobject_cast<LengthField*>(w)) field->followDisplayedUnit();
}

QString lengthText(double millimetres, int decimals) {
  return QLocale().toString(millimetres / perShownUnit(), 'f', shownDecimals(decimals)) + unitSuffix();
}

LengthField::LengthField(QWidget* parent) : QDoubleSpinBox(parent) { followDisplayedUnit(); }

void LengthField::followDisplayedUnit() {
  setSuffix(unitSuffix());  // re-renders the text through textFromValue; value() is unchanged
}

QString LengthField::textFromValue(double millimetres) const {
  return locale().toString(millimetres / perShownUnit(), 'f', shownDecimals(decimals()));
}

bool LengthField::typedNumber(const QString& text, double* shown) const {
  QString t = text.trimmed();
  if (!suffix().isEmpty() && t.endsWith(suffix().trimmed())) t.chop(suffix().trimmed().size());
  bool ok = false;
  *shown = locale().toDouble(t.trimmed(), &ok);
  return ok;
}

double LengthField::valueFromText(const QString& text) const {
  double shown = 0;
  return typedNumber(text, &shown) ? shown * perShownUnit() : value();
}

QValidator::State LengthField::validate(QString& text, int&) const {
  double shown = 0;
  if (!typedNumber(text, &shown)) return QValidator::Intermediate;  // still being typed
  const double mm = shown * perShownUnit();
  return mm >= minimum() && mm <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
}

LengthField* makeLengthField(QWidget* parent, const char* name, double loMm, double hiMm, int decimals,
                             const QString& tip) {
  auto* s = new LengthField(parent);
  s->setObjectName(name);
  s->setRange(loMm, hiMm);
  s->setDecimals(decimals);
  s->setToolTip(tip);
  return s;
}

}  // namespace cw::views
