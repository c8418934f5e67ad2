// Preferences and per-project settings, as a designer meets them: File > Preferences changes
// the unit lengths are shown in, a new surface's rod radius and the first analysis's material,
// at once and for the next session; a saved project reopens with its analysis settings and
// its camera.
#include "app/gui/analysis_wiring.h"
#include "app/gui/main_window.h"
#include "commands/autosave.h"
#include "commands/document.h"
#include "core/analysis/material_presets.h"
#include "views/analysis_panel.h"
#include "views/preferences_dialog.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <cmath>

using namespace cw;

namespace {

QString sample(const char* name) { return QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/") + name; }

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2));
}

/** Picks `text` in a combo box as a person would: open it, click nothing else, choose by keys. */
void choose(QComboBox* box, const QString& text) {
  const int index = box->findText(text);
  QVERIFY2(index >= 0, qPrintable(text));
  box->setFocus();
  while (box->currentIndex() < index) QTest::keyClick(box, Qt::Key_Down);
  while (box->currentIndex() > index) QTest::keyClick(box, Qt::Key_Up);
}

void typeInto(QAbstractSpinBox* field, const QString& text) {
  field->setFocus();
  field->selectAll();
  QTest::keyClicks(field, text);
  QTest::keyClick(field, Qt::Key_Tab);
}

}  // namespace

class PreferencesTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_;

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkPreferencesTest");
  }
  void init() {
    QSettings().clear();  // each test starts from a first session
    views::setDisplayedLengthUnit(views::LengthUnit::Millimetre);
  }
  void cleanupTestCase() { QSettings().clear(); }

  void preferencesApplyAtOnceAndForTheNextSession() {
    app::MainWindow w(recovery_.path());
    w.resize(1600, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* panel = w.findChild<views::AnalysisPanel*>("analysisPanel");
    auto* search = panel->findChild<QDoubleSpinBox*>("analysisSearchRadius");
    QVERIFY(search->text().endsWith(" mm"));
    const double searchMm = search->value();

    bool driven = false;
    QTimer::singleShot(0, this, [&] {
      auto* dialog = qobject_cast<views::PreferencesDialog*>(QApplication::activeModalWidget());
      QVERIFY(dialog);
      choose(dialog->findChild<QComboBox*>("preferencesUnit"), "Inches (in)");
      // The field follows the unit chosen only after OK: it is typed in the unit shown now (mm).
      typeInto(dialog->findChild<QDoubleSpinBox*>("preferencesRodRadius"), "0.508");
      choose(dialog->findChild<QComboBox*>("preferencesMaterial"), "Sterling silver (cast)");
      typeInto(dialog->findChild<QSpinBox*>("preferencesAutosave"), "7");
      test::saveShot(*dialog, "preferences_dialog.png");
      QTest::mouseClick(dialog->findChild<QDialogButtonBox*>()->button(QDialogButtonBox::Ok), Qt::LeftButton);
      driven = true;
    });
    w.findChild<QAction*>("actionPreferences")->trigger();
    QVERIFY(driven);

    // At once: lengths in inches (the value underneath unchanged), the autosave interval, and
    // a new project's first analysis assumes silver.
    QVERIFY2(search->text().endsWith(" in"), qPrintable(search->text()));
    QCOMPARE(search->value(), searchMm);
    QCOMPARE(search->text(), QLocale().toString(searchMm / 25.4, 'f', search->decimals() + 1) + " in");
    QCOMPARE(w.autosave().interval(), 7 * 60 * 1000);
    QCOMPARE(w.document().defaultRodRadiusMm(), 0.508);
    w.startNewProject();
    const core::MaterialPreset* silver = core::findMaterialPreset("Sterling silver (cast)");
    QCOMPARE(panel->settings().youngsModulusMpa, silver->youngsModulusMpa);
    QCOMPARE(panel->settings().densityGPerCm3, silver->densityGPerCm3);
    QCOMPARE(panel->materialBox()->currentText(), QStringLiteral("Sterling silver (cast)"));
    test::saveShot(w, "preferences_inches.png");

    // The next session starts with them; a surface imported there gets the preferred radius.
    app::MainWindow next(recovery_.path());
    QCOMPARE(next.preferences().lengthUnit, views::LengthUnit::Inch);
    QCOMPARE(next.preferences().defaultRodRadiusMm, 0.508);
    QCOMPARE(next.preferences().defaultMaterial, QStringLiteral("Sterling silver (cast)"));
    QCOMPARE(next.autosave().interval(), 7 * 60 * 1000);
    QString error;
    QVERIFY2(next.openPath(sample("bunny.obj"), &error), qPrintable(error));
    const auto& v = next.document().mesh().vertices;
    const double diagonal = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
    const double size = next.document().project().parameters.modelSizeMm;
    QCOMPARE(next.document().project().parameters.rodRadius, commands::Document::defaultRodRadius(diagonal, size, 0.508));

    next.applyPreferences(views::Preferences{});  // back to millimetres for the tests after
    QVERIFY(search->text().endsWith(" mm"));
  }

  void aProjectReopensWithItsAnalysisSettingsAndCamera() {
    QTemporaryDir dir;
    const QString path = dir.filePath("remembered.cwk");
    views::AnalysisSettings chosen;
    core::CameraView looked;
    {
      app::MainWindow w(recovery_.path());
      w.resize(1600, 1000);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QString error;
      QVERIFY2(w.openPath(sample("icosphere.obj"), &error), qPrintable(error));
      w.document().setNetworkLive(test::twoCircles(*w.document().surface()));
      QVERIFY2(w.savePath(path, &error), qPrintable(error));
      QVERIFY(!w.document().isModified());
      // Turning the camera is not a change that asks to be saved.
      w.view().rotateCamera(40, 25);
      QVERIFY(!w.document().isModified());

      auto* panel = w.findChild<views::AnalysisPanel*>("analysisPanel");
      typeInto(panel->findChild<QSpinBox*>("analysisModeCount"), "7");
      typeInto(panel->findChild<QDoubleSpinBox*>("analysisSearchRadius"), "12.5");
      auto* material = panel->materialBox();
      choose(material, "PLA (filament)");
      emit material->activated(material->currentIndex());  // as a click on the item does
      QCOMPARE(panel->settings().youngsModulusMpa, 3500.0);
      chosen = panel->settings();
      QSignalSpy ended(w.findChild<app::AnalysisWiring*>(), &app::AnalysisWiring::runEnded);
      QTest::mouseClick(panel->runButton(), Qt::LeftButton);
      QTest::mouseClick(panel->cancelButton(), Qt::LeftButton);
      QVERIFY(ended.count() > 0 || ended.wait(120000));
      // Run made the settings part of the project: a change to save, not an undo step.
      QVERIFY(w.document().settings().analysis && *w.document().settings().analysis == chosen);
      QVERIFY(w.document().isModified());
      QVERIFY2(w.savePath(path, &error), qPrintable(error));
      looked = w.view().cameraView();

      // An autosave takes the camera of its moment too.
      w.view().rotateCamera(-70, 0);
      w.document().setAnalysisSettings(views::AnalysisSettings{});  // something unsaved
      QVERIFY(w.autosave().saveNow());
      const auto recovered = core::loadProject(w.autosave().recoveryFile().toStdString());
      QVERIFY(recovered.settings.camera);
      QVERIFY(distance(recovered.settings.camera->position, w.view().cameraView().position) < 1e-9);
      QVERIFY(distance(recovered.settings.camera->position, looked.position) > 1e-3);
      w.autosave().discard();
      w.document().newDocument();  // nothing to ask about on close
    }
    app::MainWindow again(recovery_.path());
    again.resize(1600, 1000);
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QString error;
    QVERIFY2(again.openPath(path, &error), qPrintable(error));
    auto* panel = again.findChild<views::AnalysisPanel*>("analysisPanel");
    QVERIFY(panel->settings() == chosen);
    QCOMPARE(panel->materialBox()->currentText(), QStringLiteral("PLA (filament)"));
    const core::CameraView shown = again.view().cameraView();
    QVERIFY(distance(shown.position, looked.position) < 1e-9);
    QVERIFY(distance(shown.focalPoint, looked.focalPoint) < 1e-9);
    QVERIFY(distance(shown.viewUp, looked.viewUp) < 1e-9);
    test::saveShot(again, "project_camera_restored.png");

    // A mesh without remembered settings: the whole surface, the default analysis settings.
    QVERIFY2(again.openPath(sample("bunny-network.cwk"), &error), qPrintable(error));
    QVERIFY(!again.document().settings().analysis);
    QCOMPARE(panel->settings().modeCount, views::AnalysisSettings{}.modeCount);
    QVERIFY(distance(again.view().cameraView().position, looked.position) > 1e-3);
  }
};

QTEST_MAIN(PreferencesTest)
#include "preferences_test.moc"
