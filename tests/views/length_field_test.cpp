// Lengths shown in the designer's unit: the value underneath stays millimetres.
#include "views/length_field.h"

#include <QApplication>
#include <QLineEdit>
#include <QTest>

using namespace cw::views;

class LengthFieldTest : public QObject {
  Q_OBJECT
private slots:
  void cleanup() { setDisplayedLengthUnit(LengthUnit::Millimetre); }

  void showsMillimetresOrInchesOfTheSameValue() {
    LengthField field;
    field.setRange(0.01, 1000);
    field.setDecimals(2);
    field.setValue(25.4);
    QCOMPARE(field.text(), QStringLiteral("25.40 mm"));
    setDisplayedLengthUnit(LengthUnit::Inch);  // every field follows at once
    QCOMPARE(field.text(), QStringLiteral("1.000 in"));
    QCOMPARE(field.value(), 25.4);
    QCOMPARE(lengthText(12.7, 1), QStringLiteral("0.50 in"));
    setDisplayedLengthUnit(LengthUnit::Millimetre);
    QCOMPARE(field.text(), QStringLiteral("25.40 mm"));
    QCOMPARE(lengthText(12.7, 1), QStringLiteral("12.7 mm"));
  }

  void typedInchesBecomeMillimetres() {
    setDisplayedLengthUnit(LengthUnit::Inch);
    LengthField field;
    field.setRange(0.01, 1000);
    field.setDecimals(3);
    field.show();
    QVERIFY(QTest::qWaitForWindowExposed(&field));
    field.selectAll();
    QTest::keyClicks(&field, "0.5");
    QTest::keyClick(&field, Qt::Key_Return);
    QCOMPARE(field.value(), 12.7);
    QCOMPARE(field.text(), QStringLiteral("0.5000 in"));
    // 50 in is over the 1000 mm maximum: never accepted (the "5" typed on the way is, 127 mm).
    field.selectAll();
    QTest::keyClicks(&field, "50");
    QTest::keyClick(&field, Qt::Key_Return);
    field.clearFocus();
    QCOMPARE(field.value(), 127.0);
    QCOMPARE(field.text(), QStringLiteral("5.0000 in"));
  }
};

QTEST_MAIN(LengthFieldTest)
#include "length_field_test.moc"
