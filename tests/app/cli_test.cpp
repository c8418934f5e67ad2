// curvework-cli is a public interface: scripts rely on its exit codes, JSON keys and files.
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QRegularExpression>
#include <QFileInfo>
#include <QTest>

#include "core/project/project.h"
#include "tests/app/cli_runner.h"

namespace {

using Run = cw::test::CliRun;

Run cli(const QStringList& args, const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
  return cw::test::runCli(args, env);
}

QString sample(const char* name) { return QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/") + name; }
QString bad(const char* name) { return QStringLiteral(CURVEWORK_TEST_DATA_DIR "/bad_meshes/") + name; }

}  // namespace

class CliTest : public QObject {
  Q_OBJECT
private slots:
  void infoReportsTheBunny() {
    const Run r = cli({"info", sample("bunny.obj")});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(j["vertices"].toInt(), 1839);
    QCOMPARE(j["faces"].toInt(), 3674);
    QCOMPARE(j["edges"].toInt(), 5511);
    QCOMPARE(j["euler_characteristic"].toInt(), 2);
    QCOMPARE(j["genus"].toInt(), 0);
    QCOMPARE(j["components"].toInt(), 1);
    QCOMPARE(j["boundary_loops"].toInt(), 0);
    QVERIFY(j["valence_histogram"].toObject().contains("10"));
    QVERIFY(j["bounding_box"].toObject().contains("diagonal"));
    QVERIFY(j["findings"].isArray());
  }

  void infoOfAnOpenMeshHasNoGenusAndSaysItIsOpen() {
    const Run r = cli({"info", sample("disk.obj")});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(j["boundary_loops"].toInt(), 1);
    QVERIFY(j["genus"].isNull());
    QVERIFY(QJsonDocument(j["findings"].toArray()).toJson().contains("open"));
  }

  void invalidInputExitsOneWithOneLineReason_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("reason");
    QTest::newRow("non-manifold") << bad("nonmanifold_edge.obj") << "non-manifold edge";
    QTest::newRow("nan") << bad("nan_coordinate.obj") << "non-finite";
    QTest::newRow("missing") << QString("/no/such/file.obj") << "no such file";
    QTest::newRow("format") << bad("unknown_format.xyz") << "unknown mesh format";
  }
  void invalidInputExitsOneWithOneLineReason() {
    QFETCH(QString, file);
    QFETCH(QString, reason);
    const Run r = cli({"info", file});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.out.isEmpty());
    QCOMPARE(r.err.count('\n'), 1);
    QVERIFY2(r.err.contains(reason.toUtf8()), r.err.constData());
  }

  void everySubcommandHasHelp() {
    for (const char* sub : {"info", "render", "demo"}) {
      const Run r = cli({sub, "--help"});
      QCOMPARE(r.exitCode, 0);
      QVERIFY2(r.out.contains(QByteArray("curvework-cli ") + sub), r.out.constData());
    }
    QCOMPARE(cli({"no-such-command"}).exitCode, 2);
  }

  void renderWritesAPngOfTheRequestedSize() {
    QTemporaryDir dir;
    const QString png = dir.filePath("view.png");
    const Run r = cli({"render", sample("bunny.obj"), "--out", png, "--size", "320x240"});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const QImage image(png);
    QCOMPARE(image.size(), QSize(320, 240));
    // The surface is drawn: the centre differs from the corner (background).
    QVERIFY(image.pixel(160, 120) != image.pixel(2, 2));
  }

  void renderWithoutADisplaySaysHowToGetOne() {
    QTemporaryDir dir;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    const Run r = cli({"render", sample("bunny.obj"), "--out", dir.filePath("x.png")}, env);
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("xvfb-run"));
  }

  void guiWithoutADisplayExplainsInsteadOfCrashing() {
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove("DISPLAY");
    env.remove("WAYLAND_DISPLAY");
    env.remove("QT_QPA_PLATFORM");
    p.setProcessEnvironment(env);
    p.start(CURVEWORK_GUI, {});
    QVERIFY(p.waitForFinished(30000));
    QCOMPARE(p.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.exitCode(), 2);
    QVERIFY(p.readAllStandardError().contains("xvfb-run"));
  }

  void repairFixesWhatItCanAndSaysWhat() {
    QTemporaryDir dir;
    const QString fixed = dir.filePath("fixed.obj"), report = dir.filePath("r.json");
    const Run r = cli({"repair", QString(CURVEWORK_TEST_DATA_DIR) + "/bad_meshes/nonmanifold_edge.obj", "--out", fixed,
                       "--report", report});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY(r.out.contains("vertices split where surface sheets met"));
    QCOMPARE(cli({"info", fixed}).exitCode, 0);  // the repaired file passes strict import
    QFile f(report);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
    QVERIFY(j["split_vertices"].toInt() > 0);
    QCOMPARE(j["faces"].toInt(), 3);
    // Not repairable: one line, nothing written.
    const QString none = dir.filePath("none.obj");
    const Run bad = cli({"repair", QString(CURVEWORK_TEST_DATA_DIR) + "/bad_meshes/out_of_range_index.obj", "--out", none});
    QCOMPARE(bad.exitCode, 1);
    QCOMPARE(bad.err.count('\n'), 1);
    QVERIFY(!QFileInfo::exists(none));
    // --repair on a command that reads a mesh.
    const QString zero = QString(CURVEWORK_TEST_DATA_DIR) + "/bad_meshes/zero_area_face.obj";
    QCOMPARE(cli({"info", zero}).exitCode, 1);
    const Run info = cli({"info", zero, "--repair"});
    QCOMPARE(info.exitCode, 0);
    QVERIFY(info.out.contains("\"repaired\": \"1 degenerate faces removed"));
  }

  void infoCountsAProjectsCurvesAndConnections() {
    const QString path = QString(CURVEWORK_TEST_DATA_DIR) + "/solver/stuck_connection.cwk";
    const cw::core::Project p = cw::core::loadProject(path.toStdString());
    QVERIFY(p.network.curveCount() > 0 && !p.network.connections().empty());
    const Run r = cli({"info", path});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(j["network_curves"].toInt(), p.network.curveCount());
    QCOMPARE(j["connections"].toInt(), static_cast<int>(p.network.connections().size()));
  }

  void demoRunsTheWholeJob() {
    QTemporaryDir dir;
    const Run r = cli({"demo", "--out", dir.filePath("out")});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QFile info(dir.filePath("out/info.json"));
    QVERIFY(info.open(QIODevice::ReadOnly));
    QCOMPARE(QJsonDocument::fromJson(info.readAll()).object()["vertices"].toInt(), 1839);
    // Each step printed with its time.
    for (const char* step : {"info", "pack", "render", "analyze", "export"})
      QVERIFY2(QRegularExpression(QString("\\n  %1 +[0-9.]+ s").arg(step)).match(QString::fromUtf8(r.out)).hasMatch(),
               r.out.constData());
    for (const char* png : {"render.png", "heatmap.png", "solid.png"}) {
      const QImage image(dir.filePath(QString("out/") + png));
      QVERIFY2(!image.isNull(), png);
      QVERIFY2(image.pixel(image.width() / 2, image.height() / 2) != image.pixel(2, 2), png);  // something drawn
    }
    QFile analysis(dir.filePath("out/analysis.json"));
    QVERIFY(analysis.open(QIODevice::ReadOnly));
    QVERIFY(!QJsonDocument::fromJson(analysis.readAll()).object()["weak_spots"].toArray().isEmpty());
    QFile report(dir.filePath("out/print-report.json"));
    QVERIFY(report.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(report.readAll()).object();
    const QJsonObject checks = j["checks"].toObject();
    QVERIFY(checks["closed"].toBool() && checks["manifold"].toBool() && !checks["self_intersecting"].toBool());
    QCOMPARE(j["files"].toArray().size(), 2);
    QVERIFY(QFileInfo(dir.filePath("out/bunny.stl")).size() == 84 + 50 * j["triangles"].toInteger());
    QVERIFY(QFileInfo(dir.filePath("out/bunny.3mf")).size() > 1000);
  }
};

QTEST_GUILESS_MAIN(CliTest)
#include "cli_test.moc"
