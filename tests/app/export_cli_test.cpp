// curvework-cli export: printable solids of packed networks, read back, accepted by a real
// slicer (PrusaSlicer), and bad requests refused without leaving a file behind.
#include "core/fabrication/solid_io.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include "tests/app/cli_runner.h"

namespace {

using Run = cw::test::CliRun;

Run cli(const QStringList& args) { return cw::test::runCli(args, QProcessEnvironment::systemEnvironment(), 300000); }

QString sample(const char* name) { return QString(CURVEWORK_RESOURCES_DIR) + "/samples/" + name; }

QJsonObject readJson(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

quint32 stlTriangleCount(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly) || f.size() < 84) return 0;
  f.seek(80);
  quint32 n = 0;
  f.read(reinterpret_cast<char*>(&n), 4);
  return n;
}

struct SlicerRun {
  int exitCode = -1;
  QString output;
};

SlicerRun slicer(const QStringList& args) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start("prusa-slicer", args);
  p.waitForFinished(300000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, QString::fromUtf8(p.readAll())};
}

}  // namespace

class ExportCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString bunny_, sphere_;

  QString path(const QString& name) const { return dir_.filePath(name); }

  /** Exit 1, one line naming the problem, and no file at `out`. */
  void expectRefused(const QStringList& args, const QString& out, const char* words) {
    const Run r = cli(QStringList{"export"} + args);
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains(words), r.err.constData());
    QCOMPARE(r.err.count('\n'), 1);
    QVERIFY2(!QFileInfo::exists(out) || QFileInfo(out).isDir(), qPrintable(out));
  }

private slots:
  void initTestCase() {
    bunny_ = path("bunny.cwk");
    sphere_ = path("sphere.cwk");
    QCOMPARE(cli({"pack", sample("bunny.obj"), "--curves", "30", "--iterations", "400", "--out", bunny_}).exitCode, 0);
    QCOMPARE(cli({"pack-sphere", "--curves", "21", "--iterations", "300", "--out", sphere_, "--stats",
                  path("sphere-stats.json")}).exitCode, 0);
  }

  void writesTheSolidAndItsReport() {
    // The packed bunny's loose circles would float above the bed (the slicer's "empty layer"):
    // the main part only.
    const Run r = cli({"export", bunny_, "--size", "100", "--radius", "0.6", "--main-part-only", "--out",
                       path("bunny.stl"), "--report", path("bunny.json")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.out.startsWith("wrote " + path("bunny.stl").toUtf8()), r.out.constData());
    const QJsonObject j = readJson(path("bunny.json"));
    for (const char* key : {"size_mm", "bounding_box_mm", "volume_mm3", "surface_area_mm2", "triangles", "vertices",
                            "components", "parts", "loose_parts", "rod_diameter_mm", "min_feature_mm",
                            "near_misses", "warnings", "checks", "voxel_mm", "file", "format", "seconds"})
      QVERIFY2(j.contains(key), key);
    const QJsonObject checks = j["checks"].toObject();
    QVERIFY(checks["manifold"].toBool() && checks["closed"].toBool() && checks["outward_oriented"].toBool());
    QVERIFY(!checks["self_intersecting"].toBool());
    QCOMPARE(j["rod_diameter_mm"].toDouble(), 1.2);
    QCOMPARE(j["voxel_mm"].toDouble(), 0.12);
    QCOMPARE(j["format"].toString(), QString("STL"));
    QCOMPARE(static_cast<qint64>(stlTriangleCount(path("bunny.stl"))), j["triangles"].toInteger());
    const QJsonArray size = j["size_mm"].toArray();
    QVERIFY(std::hypot(size[0].toDouble(), size[1].toDouble(), size[2].toDouble()) < 101);  // a part of the bunny
    QCOMPARE(j["components"].toInt(), j["parts"].toArray().size());
    QCOMPARE(j["loose_parts"].toArray().size(), j["components"].toInt() - 1);
    QVERIFY(j["loose_parts_left_out"].toBool());
    QVERIFY(j["components"].toInt() > 1);  // this packing is not connected yet
  }

  void everyFormatHoldsTheSameSolid() {
    const QStringList common{"--size", "100", "--radius", "0.6"};
    QCOMPARE(cli(QStringList{"export", sphere_, "--out", path("sphere.stl")} + common).exitCode, 0);
    QCOMPARE(cli(QStringList{"export", sphere_, "--out", path("sphere.3mf")} + common).exitCode, 0);
    QCOMPARE(cli(QStringList{"export", sphere_, "--out", path("sphere.obj"), "--report", path("s.json")} + common).exitCode, 0);
    const cw::core::SolidMesh m = cw::core::read3mf(path("sphere.3mf").toStdString());
    QCOMPARE(static_cast<qint64>(m.triangleCount()), readJson(path("s.json"))["triangles"].toInteger());
    QCOMPARE(static_cast<quint32>(m.triangleCount()), stlTriangleCount(path("sphere.stl")));
    const QJsonObject j = readJson(path("s.json"));
    const double volume = j["volume_mm3"].toDouble();
    QCOMPARE(j["components"].toInt(), 1);  // the circles touch all round
    // The circles cover the sphere, whose bounding-box diagonal is printed at 100 mm.
    const QJsonArray size = j["size_mm"].toArray();
    const double diagonal = std::hypot(size[0].toDouble(), size[1].toDouble(), size[2].toDouble());
    QVERIFY2(std::abs(diagonal - 100) < 5, qPrintable(QString::number(diagonal)));
    QVERIFY(std::abs(cw::core::signedVolume(m) - volume) < 1e-5 * volume);
  }

  void theSlicerAcceptsThem() {
    if (QStandardPaths::findExecutable("prusa-slicer").isEmpty())
      QFAIL("prusa-slicer is not installed (./build.sh installs it)");
    for (const QString& name : {QString("bunny.stl"), QString("sphere.stl"), QString("sphere.3mf")}) {
      QVERIFY2(QFileInfo::exists(path(name)), qPrintable(name));
      const SlicerRun info = slicer({"--info", path(name)});
      QCOMPARE(info.exitCode, 0);
      QVERIFY2(info.output.contains("manifold = yes"), qPrintable(info.output.right(600)));
      const auto open = QRegularExpression("open_edges = (\\d+)").match(info.output);
      QVERIFY2(!open.hasMatch() || open.captured(1) == "0", qPrintable(open.captured(0)));
      const QString gcode = path(name + ".gcode");
      const SlicerRun slice = slicer({"--export-gcode", path(name), "--output", gcode});
      QVERIFY2(slice.exitCode == 0, qPrintable(slice.output.right(600)));
      QVERIFY2(!slice.output.contains("empty layer", Qt::CaseInsensitive), qPrintable(slice.output.right(600)));
      QVERIFY(QFileInfo(gcode).size() > 1000);
    }
  }

  void badRequestsLeaveNoFile() {
    const QString out = path("bad.stl");
    expectRefused({sample("bunny.obj"), "--out", out}, out, "no curves");
    for (const char* r : {"0", "-1", "nan"}) expectRefused({bunny_, "--radius", r, "--out", out}, out, "rod radius must be positive");
    expectRefused({bunny_, "--radius", "30", "--out", out}, out, "swallows the model");
    expectRefused({bunny_, "--voxel", "0.00001", "--out", out}, out, "GB of memory");
    expectRefused({bunny_, "--voxel", "0", "--out", out}, out, "voxel size must be positive");
    expectRefused({bunny_, "--out", path("bad.step")}, path("bad.step"), "unknown extension");
    expectRefused({bunny_, "--out", path("missing/bad.stl")}, path("missing/bad.stl"), "no folder");
    QDir(dir_.path()).mkdir("taken.stl");
    expectRefused({bunny_, "--out", path("taken.stl")}, path("taken.stl"), "is a folder");
    expectRefused({path("nothing.cwk"), "--out", out}, out, "nothing.cwk");
    QCOMPARE(cli({"export", bunny_}).exitCode, 2);  // no --out: a usage error
    QCOMPARE(cli({"export", bunny_, "--out", out, "--radius", "thick"}).exitCode, 2);
  }

  void aFailedExportKeepsTheOldFile() {
    const QString out = path("keep.stl");
    QFile f(out);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("the previous solid");
    f.close();
    expectRefused({bunny_, "--radius", "30", "--out", out}, path("none"), "swallows");
    QFile back(out);
    QVERIFY(back.open(QIODevice::ReadOnly));
    QCOMPARE(back.readAll(), QByteArray("the previous solid"));
  }
};

QTEST_GUILESS_MAIN(ExportCliTest)
#include "export_cli_test.moc"
