// curvework-cli pack: deformable packing on a mesh or a project; its statistics keys, files and
// exit codes are a public interface, and its projects must open in render and analyze.
#include "core/library/presets.h"
#include "core/project/project.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

#include "tests/app/cli_runner.h"

namespace {

using Run = cw::test::CliRun;

Run cli(const QStringList& args) { return cw::test::runCli(args); }

QString sample(const char* name) { return QString(CURVEWORK_RESOURCES_DIR) + "/samples/" + name; }

QJsonObject readJson(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

}  // namespace

class PackCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_, stats_;
  Run run_{};

private slots:
  void initTestCase() {
    project_ = dir_.filePath("bunny-pack.cwk");
    stats_ = dir_.filePath("stats.json");
    run_ = cli({"pack", sample("bunny.obj"), "--curves", "8", "--iterations", "20", "--coverage", "1.2", "--out",
                project_, "--stats", stats_});
  }

  void writesTheStatisticsAndTheProject() {
    QCOMPARE(run_.exitCode, 0);
    QVERIFY(run_.out.startsWith("pack: 8 curves"));
    const QJsonObject j = readJson(stats_);
    for (const char* key : {"curves", "d_min", "dofs", "energy", "intersection_cuts", "iterations",
                            "min_curve_distance", "seconds_per_iteration", "total_seconds", "rejected_steps",
                            "converged", "target_scale", "surface_area", "rod_radius", "d_max"})
      QVERIFY2(j.contains(key), key);
    QCOMPARE(j["curves"].toInt(), 8);
    QCOMPARE(j["dofs"].toInt(), 8 * 79);
    QCOMPARE(j["iterations"].toInt(), 20);
    QCOMPARE(j["energy"].toArray().size(), 20);
    QVERIFY(j["energy"].toArray().last().toDouble() < j["energy"].toArray().first().toDouble());
    // Lengths are relative to the bunny's bounding-box diagonal (15.757).
    const double rod = j["rod_radius"].toDouble();
    QVERIFY(std::abs(rod - 15.757 * 0.01 / (2 * std::sqrt(3.0))) < 1e-3);
    QCOMPARE(j["d_min"].toDouble(), rod / 2);
    QVERIFY(j["target_scale"].toDouble() > 0 && j["surface_area"].toDouble() > 0);

    const cw::core::Project p = cw::core::loadProject(project_.toStdString());
    QCOMPARE(p.mesh.vertexCount(), 1839);
    QCOMPARE(p.meshSource, std::string("bunny.obj"));
    QCOMPARE(p.parameters.rodRadius, p.network.parameters().rodRadius);
    QCOMPARE(p.network.curveCount(), 8);
    QCOMPARE(p.network.faceCount(), p.mesh.faceCount());
    // A new project's library holds the presets, the packed curve among them: the Circle,
    // sampled as the packed circles are.
    QCOMPARE(p.library.curves, cw::core::allPresets());
    QCOMPARE(p.library.curves[0].name, std::string("Circle"));
    QCOMPARE(p.library.curves[0].sampleCount, 39);
    for (const auto& c : p.network.curves()) {
      QCOMPARE(int(c.points.size()), 39);
      QVERIFY(c.rest.closed);
      QVERIFY(c.targetScale.has_value());
      QVERIFY(c.scale > 0 && c.scale < *c.targetScale);
    }
  }

  void analyzeAcceptsTheResult() {
    const Run r = cli({"analyze", project_, "--modes", "6", "--geodesics", "euclidean"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    // Eight separate circles (not grown into contact yet): eight components, the largest analysed.
    QCOMPARE(j["model"].toObject()["components"].toArray().size(), 8);
    QVERIFY(!j["eigenvalues"].toArray().isEmpty());
  }

  void renderAcceptsTheResult() {
    if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
      QSKIP("render needs a display (run under xvfb-run)");
    const QString png = dir_.filePath("pack.png");
    const Run r = cli({"render", project_, "--out", png, "--size", "320x240"});
    QCOMPARE(r.exitCode, 0);
    // The PNG signature, then the IHDR chunk with width and height (big-endian).
    QFile f(png);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray head = f.read(24);
    QVERIFY(head.startsWith("\x89PNG\r\n\x1a\n"));
    auto be32 = [&](int at) {
      return (uchar(head[at]) << 24) | (uchar(head[at + 1]) << 16) | (uchar(head[at + 2]) << 8) | uchar(head[at + 3]);
    };
    QCOMPARE(be32(16), 320);
    QCOMPARE(be32(20), 240);
  }

  void packsAProjectKeepingItsMeshSource() {
    const QString again = dir_.filePath("again.cwk");
    const Run r = cli({"pack", project_, "--curves", "3", "--iterations", "2", "--out", again});
    QCOMPARE(r.exitCode, 0);
    const cw::core::Project p = cw::core::loadProject(again.toStdString());
    QCOMPARE(p.network.curveCount(), 3);
    QCOMPARE(p.meshSource, std::string("bunny.obj"));
    QCOMPARE(p.library.curves, cw::core::allPresets());  // the same circle again: not added twice
    // Circles of another vertex count are another library curve.
    const QString coarse = dir_.filePath("coarse.cwk");
    QCOMPARE(cli({"pack", project_, "--curves", "3", "--iterations", "2", "--vertices", "24", "--out", coarse}).exitCode, 0);
    const cw::core::Project q = cw::core::loadProject(coarse.toStdString());
    QCOMPARE(q.library.size(), static_cast<int>(cw::core::allPresets().size()) + 1);
    QCOMPARE(q.library.curves.back().name, std::string("Circle 2"));
    QCOMPARE(q.library.curves.back().sampleCount, 24);
  }

  void refusesBadInputAndWritesNothing() {
    const QString out = dir_.filePath("bad.cwk"), stats = dir_.filePath("bad.json");
    auto refused = [&](QStringList args, int code, const char* says) {
      args << "--out" << out << "--stats" << stats;
      const Run r = cli(args);
      if (r.exitCode != code) qWarning() << args << r.exitCode << r.err;
      const bool ok = r.exitCode == code && r.err.contains(says) && !QFile::exists(out) && !QFile::exists(stats);
      if (!ok) qWarning() << args << r.err;
      return ok;
    };
    const QString bunny = sample("bunny.obj");
    QVERIFY(refused({"pack", bunny}, 2, "--curves N is required"));
    QVERIFY(refused({"pack", bunny, "--curves", "many"}, 2, "--curves must be an integer"));
    QVERIFY(refused({"pack", "--curves", "3"}, 2, "wrong number of arguments"));
    QVERIFY(refused({"pack", bunny, "--curves", "0"}, 1, "at least one curve"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--coverage", "0"}, 1, "coverage"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--coverage", "-1"}, 1, "coverage"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--rod-radius", "0"}, 1, "rod radius"));
    QVERIFY(refused({"pack", dir_.filePath("missing.obj"), "--curves", "3"}, 1, "missing.obj"));
    QVERIFY(refused({"pack", bunny, "--curves", "100000"}, 1, "too many curves"));
    QCOMPARE(cli({"pack", "--help"}).exitCode, 0);
  }
};

QTEST_GUILESS_MAIN(PackCliTest)
#include "pack_cli_test.moc"
