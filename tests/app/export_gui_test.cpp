// File > Export for Printing as a designer uses it: the dialog, the export in the background,
// the solid previewed in the 3D view and the report in the Print dock; Cancel leaves no file.
#include "app/gui/export_wiring.h"
#include "app/gui/main_window.h"
#include "commands/document.h"
#include "core/fabrication/solid_io.h"
#include "views/export_dialog.h"
#include "views/print_panel.h"
#include "views/surface_view.h"
#include "tests/app/gui_test_support.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

using namespace cw;

class ExportGuiTest : public QObject {
  Q_OBJECT
  QTemporaryDir recovery_, out_;

  /** Two connected circles and a loner on the icosphere. */
  void open(app::MainWindow& w) {
    w.resize(1600, 1000);
    w.show();
    QString error;
    if (!w.openPath(QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj"), &error))
      qFatal("open: %s", qPrintable(error));
    const auto& surface = *w.document().surface();
    core::Network net = test::twoCircles(surface);
    net.addCurve(test::circleOn(surface, Eigen::Vector3d(0, -0.3, 1), 0.25, 40));
    w.document().setNetworkLive(net);
    QVERIFY(QTest::qWaitForWindowExposed(&w));
  }

  views::PrintPanel* panel(app::MainWindow& w) { return w.findChild<views::PrintPanel*>("printPanel"); }

  /** Fills in the modal dialog once it is open, then presses Export. */
  void answerDialog(const QString& path, const QString& format) {
    QTimer::singleShot(0, this, [path, format] {
      auto* dialog = qobject_cast<views::ExportDialog*>(QApplication::activeModalWidget());
      if (!dialog) return;
      dialog->formatBox()->setCurrentIndex(dialog->formatBox()->findData(format));
      dialog->pathEdit()->setText(path);
      saveShotLater(*dialog);
      dialog->accept();
    });
  }

  static void saveShotLater(QWidget& w) { test::saveShot(w.grab().toImage(), "export_dialog.png"); }

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("CurveworkTest");
  }

  void exportFromTheMenuPreviewsTheSolid() {
    app::MainWindow w(recovery_.path());
    open(w);
    views::PrintPanel* p = panel(w);
    QVERIFY(p);
    QTest::qWait(100);
    const QImage network = w.view().grabView();
    QAction* action = w.findChild<QAction*>("exportForPrinting");
    QVERIFY(action);
    const QString path = out_.filePath("rings.stl");
    QSignalSpy ended(&w.exportWiring(), &app::ExportWiring::exportEnded);
    answerDialog(path, "stl");
    action->trigger();
    QVERIFY(ended.count() == 1 || ended.wait(120000));
    QVERIFY2(ended.first().at(0).toBool(), qPrintable(ended.first().at(1).toString()));
    QVERIFY(QFileInfo::exists(path));

    // The preview replaces the tubes in the 3D view.
    QVERIFY(w.view().solidShown());
    QVERIFY(p->showSolidBox()->isChecked());
    QTest::qWait(100);
    const QImage solid = w.view().grabView();
    test::saveShot(solid, "export_solid_preview.png");
    test::saveShot(w, "export_main_window.png");
    test::saveShot(*p, "export_print_panel.png");
    QVERIFY(p->isVisible());  // the Print dock came to the front
    QVERIFY2(test::differingPixels(network, solid) > 300, qPrintable(QString::number(test::differingPixels(network, solid))));
    QVERIFY(p->summaryLabel()->text().contains("triangles"));
    QVERIFY(p->statusLabel()->text().startsWith("Wrote rings.stl"));

    // The file holds what the report says.
    OpenMesh::TriMesh_ArrayKernelT<> back;
    QVERIFY(OpenMesh::IO::read_mesh(back, path.toStdString()));
    QVERIFY(p->summaryLabel()->text().contains(QString("%1 triangles").arg(back.n_faces())));

    // The loner is a loose part: listed first, and clicking it frames it in the view.
    QVERIFY(p->issueList()->count() >= 1);
    QVERIFY(p->issueList()->item(0)->text().startsWith("Loose part: curves 2"));
    p->issueList()->setCurrentRow(0);
    QTest::qWait(100);
    const Eigen::Vector3d focus = w.view().focalPoint();
    const QPoint at = w.view().project(focus);
    QVERIFY(w.view().rect().contains(at));
    QVERIFY((focus - Eigen::Vector3d(0, -0.3, 1).normalized() * focus.norm()).norm() < 0.2);
    test::saveShot(w.view().grabView(), "export_loose_part_framed.png");

    // Back to the network.
    p->showSolidBox()->setChecked(false);
    QVERIFY(!w.view().solidShown());
    w.view().resetCamera();
    QTest::qWait(100);
    const QImage again = w.view().grabView();
    test::saveShot(network, "export_network_before.png");
    test::saveShot(again, "export_network_again.png");
    QVERIFY2(test::differingPixels(network, again) < test::differingPixels(network, solid) / 4,
             qPrintable(QString("%1 vs %2").arg(test::differingPixels(network, again)).arg(test::differingPixels(network, solid))));
  }

  void cancelLeavesNoFile() {
    app::MainWindow w(recovery_.path());
    open(w);
    views::PrintPanel* p = panel(w);
    views::ExportSettings s = w.exportWiring().defaultSettings();
    s.path = out_.filePath("cancelled.3mf");
    s.voxelsPerRadius = 8.0;  // fine: long enough to be cancelled
    QSignalSpy ended(&w.exportWiring(), &app::ExportWiring::exportEnded);
    QVERIFY(w.exportWiring().start(s));
    QVERIFY(p->cancelButton()->isEnabled());
    QTest::mouseClick(p->cancelButton(), Qt::LeftButton);
    QVERIFY(ended.count() == 1 || ended.wait(120000));
    QCOMPARE(ended.first().at(0).toBool(), false);
    QVERIFY(p->statusLabel()->text().contains("cancelled"));
    QVERIFY(!QFileInfo::exists(s.path));
    QVERIFY(!w.view().solidShown());
    QVERIFY(p->exportButton()->isEnabled());
  }

  void aFailedExportSaysWhyAndKeepsTheOldFile() {
    app::MainWindow w(recovery_.path());
    open(w);
    views::PrintPanel* p = panel(w);
    const QString path = out_.filePath("kept.stl");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("old");
    f.close();
    views::ExportSettings s = w.exportWiring().defaultSettings();
    s.path = path;
    s.rodRadiusMm = 40.0;  // swallows the 100 mm model
    QSignalSpy ended(&w.exportWiring(), &app::ExportWiring::exportEnded);
    QVERIFY(w.exportWiring().start(s));
    QVERIFY(ended.count() == 1 || ended.wait(60000));
    QCOMPARE(ended.first().at(0).toBool(), false);
    QVERIFY2(p->statusLabel()->text().contains("swallows the model"), qPrintable(p->statusLabel()->text()));
    QFile back(path);
    QVERIFY(back.open(QIODevice::ReadOnly));
    QCOMPARE(back.readAll(), QByteArray("old"));
  }

  void theDialogStartsFromTheDocument() {
    app::MainWindow w(recovery_.path());
    open(w);
    const views::ExportSettings s = w.exportWiring().defaultSettings();
    const core::ProjectParameters& params = w.document().project().parameters;
    QCOMPARE(s.sizeMm, params.modelSizeMm);
    QVERIFY(std::abs(s.rodRadiusMm - params.rodRadius * params.modelSizeMm / w.document().surface()->scale()) < 1e-9);
    QVERIFY(s.path.endsWith(".stl"));
    views::ExportDialog dialog;
    dialog.setSettings(s);
    dialog.formatBox()->setCurrentIndex(dialog.formatBox()->findData("3mf"));
    QVERIFY(dialog.settings().path.endsWith(".3mf"));  // the file name follows the format
    QCOMPARE(dialog.settings().voxelsPerRadius, 5.0);
  }
};

QTEST_MAIN(ExportGuiTest)
#include "export_gui_test.moc"
