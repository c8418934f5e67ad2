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

void writeText(const QString& path, const QString& text) {
  QFile f(path);
  if (f.open(QIODevice::WriteOnly)) f.write(text.toUtf8());
}

QByteArray readBytes(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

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

  void packsAMixOfLibraryCurvesAtPaintedSizesTheSameOnAnyThreadCount() {
    // Sizes from a file, larger on one half of the bunny (its control vertices' x above 0).
    const cw::core::Project bunny = cw::core::loadProject(project_.toStdString());
    QString sizing = "# one size per control vertex\n";
    for (int v = 0; v < bunny.mesh.vertexCount(); ++v) sizing += bunny.mesh.vertices(v, 0) > 0 ? "1.0\n" : "0.6\n";
    const QString sizes = dir_.filePath("sizes.txt");
    writeText(sizes, sizing);
    QStringList args{"pack", sample("bunny.obj"), "--curves", "16", "--curve", "heart:3", "--curve", "CIRCLE:1",
                     "--sizing", sizes, "--orientation", "random", "--seed", "7", "--iterations", "15"};
    const QString one = dir_.filePath("one.cwk"), two = dir_.filePath("two.cwk"), stats = dir_.filePath("mix.json");
    QCOMPARE(cli(args + QStringList{"--threads", "1", "--out", one, "--stats", stats}).exitCode, 0);
    QCOMPARE(cli(args + QStringList{"--threads", "2", "--out", two}).exitCode, 0);
    QVERIFY(!readBytes(one).isEmpty());
    QCOMPARE(readBytes(one), readBytes(two));  // byte for byte
    const QJsonObject j = readJson(stats);
    QCOMPARE(j["curve_counts"].toObject()["Heart"].toInt(), 12);
    QCOMPARE(j["curve_counts"].toObject()["Circle"].toInt(), 4);
    QCOMPARE(j["seed"].toInt(), 7);
    QCOMPARE(j["orientation"].toString(), QString("random"));
    QCOMPARE(j["coverage"].toArray().size(), 15);
    const cw::core::Project p = cw::core::loadProject(one.toStdString());
    QCOMPARE(p.network.curveCount(), 16);
    QCOMPARE(int(p.sizing.size()), bunny.mesh.vertexCount());  // the field travels with the project
    // Another seed, another packing.
    const QString other = dir_.filePath("other.cwk");
    args[args.indexOf("7")] = "8";
    QCOMPARE(cli(args + QStringList{"--out", other}).exitCode, 0);
    QVERIFY(readBytes(other) != readBytes(one));
  }

  void keepsTheLockedCurvesOfAProjectAndStopsWhenSettled() {
    cw::core::Project p = cw::core::loadProject(project_.toStdString());
    p.network.setLocked(2, true);
    const cw::core::EmbeddedCurve kept = p.network.curve(2);
    const QString locked = dir_.filePath("locked.cwk"), out = dir_.filePath("around.cwk");
    cw::core::saveProject(p, locked.toStdString());
    const QString stats = dir_.filePath("around.json");
    QCOMPARE(cli({"pack", locked, "--curves", "6", "--iterations", "400", "--until", "0.01", "--connect", "--out", out,
                  "--stats", stats})
                 .exitCode,
             0);
    const cw::core::Project q = cw::core::loadProject(out.toStdString());
    QCOMPARE(q.network.curveCount(), 7);
    QVERIFY(q.network.curve(0) == kept);
    QVERIFY(q.network.isLocked(0));
    const QJsonObject j = readJson(stats);
    QCOMPARE(j["kept_curves"].toInt(), 1);
    QVERIFY(j["settled"].toBool() || j["converged"].toBool());
    QVERIFY(j["iterations"].toInt() < 400);
    QCOMPARE(int(q.network.connections().size()), j["connections_added"].toInt());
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
    QVERIFY(refused({"pack", bunny}, 2, "give either --curves N or --density D"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--density", "0.5"}, 2, "either --curves N or --density D"));
    QVERIFY(refused({"pack", bunny, "--density", "0.5"}, 1, "--density needs a sizing field"));
    QVERIFY(refused({"pack", bunny, "--density", "2"}, 2, "--density must be a number in (0, 1]"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--curve", "hexagon"}, 1, "unknown curve \"hexagon\""));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--curve", "heart:0"}, 1, "positive number"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--curve", "heart:-1"}, 1, "positive number"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--curve", "wave"}, 1, "is open"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--orientation", "sideways"}, 1, "unknown orientation"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--keep", "some"}, 2, "--keep must be"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--seed", "-4"}, 2, "--seed must be"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--until", "x"}, 2, "--until must be a number"));
    const QString shortSizing = dir_.filePath("short.txt"), badSizing = dir_.filePath("bad-sizing.txt");
    writeText(shortSizing, "1 2 3\n");
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--sizing", shortSizing}, 1, "has 3 values, but the mesh has"));
    writeText(badSizing, QString("0.5 ").repeated(1838) + "nan\n");
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--sizing", badSizing}, 1, "the size at vertex 1838 is nan"));
    QVERIFY(refused({"pack", bunny, "--curves", "3", "--sizing", dir_.filePath("none.txt")}, 1, "cannot read"));
    writeText(badSizing, QString("0.9 ").repeated(1839));
    QVERIFY(refused({"pack", bunny, "--curves", "2000", "--sizing", badSizing}, 1, "the surface holds about"));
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
