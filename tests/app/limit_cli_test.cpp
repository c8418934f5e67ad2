// curvework-cli limit: scripts read its JSON keys and rely on its exit codes, so both are an
// interface (docs/cli-limit.md).
#include "core/mesh/mesh_import.h"
#include "core/surface/limit_surface.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

namespace {

struct Run {
  int exitCode;
  QByteArray out, err;
};

Run cli(const QStringList& args, const QByteArray& input = {}) {
  QProcess p;
  p.start(CURVEWORK_CLI, args);
  if (!input.isEmpty()) p.write(input);
  p.closeWriteChannel();
  p.waitForFinished(60000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
          p.readAllStandardError()};
}

QString sample(const char* name) { return QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/") + name; }

Eigen::Vector3d vec(const QJsonValue& v) {
  const QJsonArray a = v.toArray();
  return a.size() == 3 ? Eigen::Vector3d(a[0].toDouble(), a[1].toDouble(), a[2].toDouble())
                       : Eigen::Vector3d::Constant(std::nan(""));
}

/** The JSON point equals the library's evaluation (JSON numbers round-trip doubles). */
void compare(const QJsonObject& j, const cw::core::LimitSurface& s) {
  const cw::core::SurfacePoint p{j["face"].toInt(), j["u"].toDouble(), j["v"].toDouble()};
  const cw::core::SurfaceEval e = s.evaluate(p);
  const std::pair<const char*, Eigen::Vector3d> expected[] = {{"position", e.x}, {"x_u", e.xu},   {"x_v", e.xv},
                                                              {"x_uu", e.xuu},   {"x_uv", e.xuv}, {"x_vv", e.xvv},
                                                              {"normal", e.normal}};
  for (const auto& [key, value] : expected) {
    QVERIFY2(j.contains(key), key);
    QVERIFY2((vec(j[key]) - value).norm() <= 1e-15 * (1 + value.norm()), key);
  }
}

}  // namespace

class LimitCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

private slots:
  void evaluatesEachPointGivenWithAt() {
    const Run r = cli({"limit", sample("bunny.obj"), "--at", "0 0.2 0.3", "--at", "17,1,0", "--at", "3674\t0 0"});
    QCOMPARE(r.exitCode, 1);  // face 3674 does not exist: the bunny has 3674 faces
    QVERIFY(r.out.isEmpty());
    const Run ok = cli({"limit", sample("bunny.obj"), "--at", "0 0.2 0.3", "--at", "17,1,0", "--at", "3673 0 0"});
    QCOMPARE(ok.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(ok.out).object();
    QCOMPARE(j["faces"].toInt(), 3674);
    const QJsonArray points = j["points"].toArray();
    QCOMPARE(points.size(), 3);
    QCOMPARE(points[1].toObject()["face"].toInt(), 17);
    QCOMPARE(points[1].toObject()["u"].toDouble(), 1.0);
    const cw::core::LimitSurface s(cw::core::importMesh(sample("bunny.obj").toStdString()).mesh);
    for (const QJsonValue& p : points) compare(p.toObject(), s);
  }

  void readsAPointsFileOrStandardInput() {
    const QString file = dir_.filePath("points.txt");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("# face u v\n5 0.1 0.1\n\n  6 0.25 0.5  \n7,0,1\n");
    f.close();
    const Run r = cli({"limit", sample("disk.obj"), "--points", file});
    QCOMPARE(r.exitCode, 0);
    const QJsonArray points = QJsonDocument::fromJson(r.out).object()["points"].toArray();
    QCOMPARE(points.size(), 3);
    const cw::core::LimitSurface s(cw::core::importMesh(sample("disk.obj").toStdString()).mesh);
    for (const QJsonValue& p : points) compare(p.toObject(), s);
    const Run piped = cli({"limit", sample("disk.obj"), "--points", "-"}, "5 0.1 0.1\n6 0.25 0.5\n7 0 1\n");
    QCOMPARE(piped.exitCode, 0);
    QCOMPARE(QJsonDocument::fromJson(piped.out).object()["points"], QJsonValue(points));
  }

  void badPointsExitOneWithOneLineReason_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("reason");
    const QString bunny = sample("bunny.obj");
    QTest::newRow("face range") << QStringList{bunny, "--at", "-1 0.2 0.2"} << "face index out of range";
    QTest::newRow("outside") << QStringList{bunny, "--at", "2 0.7 0.5"} << "outside its triangle";
    QTest::newRow("negative") << QStringList{bunny, "--at", "2 -0.1 0.5"} << "outside its triangle";
    QTest::newRow("nan") << QStringList{bunny, "--at", "2 nan 0.5"} << "non-finite";
    QTest::newRow("two numbers") << QStringList{bunny, "--at", "2 0.5"} << "expected three numbers";
    QTest::newRow("not a number") << QStringList{bunny, "--at", "2 x 0.5"} << "is not a number";
    QTest::newRow("fractional face") << QStringList{bunny, "--at", "2.5 0.1 0.1"} << "not an integer";
    QTest::newRow("missing file") << QStringList{bunny, "--points", "/no/such/points.txt"} << "cannot open";
    QTest::newRow("bad mesh") << QStringList{QStringLiteral(CURVEWORK_TEST_DATA_DIR "/bad_meshes/nonmanifold_edge.obj"),
                                             "--at", "0 0.1 0.1"}
                              << "non-manifold edge";
  }
  void badPointsExitOneWithOneLineReason() {
    QFETCH(QStringList, args);
    QFETCH(QString, reason);
    const Run r = cli(QStringList{"limit"} + args);
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.out.isEmpty());
    QCOMPARE(r.err.count('\n'), 1);
    QVERIFY2(r.err.contains(reason.toUtf8()), r.err.constData());
  }

  void aBadLineInAPointsFileIsNamed() {
    const QString file = dir_.filePath("bad.txt");
    QFile f(file);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("1 0.1 0.1\n# fine so far\n2 0.1\n");
    f.close();
    const Run r = cli({"limit", sample("bunny.obj"), "--points", file});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("bad.txt line 3"), r.err.constData());
  }

  void wrongUsageExitsTwo() {
    QCOMPARE(cli({"limit", sample("bunny.obj")}).exitCode, 2);  // no points
    QCOMPARE(cli({"limit", sample("bunny.obj"), "--at", "0 0 0", "--points", "x"}).exitCode, 2);
    QCOMPARE(cli({"limit", "--at", "0 0 0"}).exitCode, 2);  // no mesh
    const Run help = cli({"limit", "--help"});
    QCOMPARE(help.exitCode, 0);
    QVERIFY(help.out.contains("--points"));
  }
};

QTEST_GUILESS_MAIN(LimitCliTest)
#include "limit_cli_test.moc"
