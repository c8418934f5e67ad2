#pragma once
#include <QDoubleSpinBox>
#include <QString>

namespace cw::views {

/** The unit the workstation shows lengths in (Preferences). Values are always millimetres
 *  underneath: only what the designer reads and types changes. */
enum class LengthUnit { Millimetre, Inch };

/** The unit shown now, and a change of it (every LengthField updates at once). */
LengthUnit displayedLengthUnit();
void setDisplayedLengthUnit(LengthUnit unit);

/** "12.5 mm" or "0.492 in": a length in millimetres as shown in the displayed unit, with
 *  `decimals` decimals in millimetres (one more in inches, which are 25.4 times larger). */
QString lengthText(double millimetres, int decimals);

/** A spin box whose value() is millimetres, shown and typed in the displayed unit. Range,
 *  decimals and steps are given in millimetres, as for a plain QDoubleSpinBox. */
class LengthField : public QDoubleSpinBox {
  Q_OBJECT
public:
  explicit LengthField(QWidget* parent = nullptr);
  /** Re-reads the displayed unit (setDisplayedLengthUnit calls it on every field). */
  void followDisplayedUnit();

protected:
  QString textFromValue(double millimetres) const override;
  double valueFromText(const QString& text) const override;
  QValidator::State validate(QString& text, int& pos) const override;

private:
  /** The typed number in the displayed unit, without the suffix; false if it is none. */
  bool typedNumber(const QString& text, double* shown) const;
};

/** A LengthField with object name `name` (tests find it by it); range and decimals in mm. */
LengthField* makeLengthField(QWidget* parent, const char* name, double loMm, double hiMm, int decimals,
                             const QString& tip);

}  // namespace cw::views
