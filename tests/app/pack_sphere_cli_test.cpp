// curvework-cli pack-sphere: its statistics keys, files and exit codes are a public interface.
#include "core/project/project.h"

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

Run cli(const QStringList& args) {
  QProcess p;
  p.start(CURVEWORK_CLI, args);
  p.waitForFinished(120000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
          p.readAllStandardError()};
}

}  // namespace

class PackSphereCliTest : public QObject {
  Q_OBJECT
private slots:
  void writesTheStatisticsAndTheProject() {
    QTemporaryDir dir;
    const QString stats = dir.filePath("stats.json"), out = dir.filePath("result.cwk");
    const Run r = cli({"pack-sphere", "--curves", "5", "--iterations", "40", "--out", out, "--stats", stats});
    QCOMPARE(r.exitCode, 0);
    QFile f(stats);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
    QStringList keys = j.keys();
    keys.sort();
    QCOMPARE(keys, (QStringList{"curves", "d_min", "dofs", "energy", "intersection_cuts", "iterations",
                                "min_curve_distance", "seconds_per_iteration", "total_seconds"}));
    QCOMPARE(j["curves"].toInt(), 5);
    QCOMPARE(j["dofs"].toInt(), 5 * 79);
    QCOMPARE(j["iterations"].toInt(), 40);
    QCOMPARE(j["energy"].toArray().size(), 40);
    QCOMPARE(j["d_min"].toDouble(), 0.005);
    QVERIFY(j["min_curve_distance"].toDouble() > 0.005);
    const QJsonObject t = j["seconds_per_iteration"].toObject();
    QVERIFY(t["mean"].toDouble() > 0 && t["median"].toDouble() > 0 && t["max"].toDouble() >= t["mean"].toDouble());
    // The energy goes down as the circles grow toward their target.
    QVERIFY(j["energy"].toArray().last().toDouble() < j["energy"].toArray().first().toDouble());

    const cw::core::Project p = cw::core::loadProject(out.toStdString());
    QCOMPARE(p.network.curveCount(), 5);
    QCOMPARE(p.network.faceCount(), p.mesh.faceCount());
    for (const auto& c : p.network.curves()) {
      QCOMPARE(int(c.points.size()), 39);
      QVERIFY(c.rest.closed);
      QVERIFY(c.targetScale.has_value());
    }
  }

  void theWholeSurfaceTermTakesOtherStepsThanTheProjectedOne() {
    // On 13 circles the exact surface term is indefinite at some vertices: the two models take
    // different steps, and both keep the curves apart.
    QTemporaryDir dir;
    auto run = [&](const QString& model) {
      const QString stats = dir.filePath(model + ".json");
      const Run r = cli({"pack-sphere", "--curves", "13", "--iterations", "60", "--hessian", model, "--stats", stats});
      QFile f(stats);
      if (r.exitCode != 0 || !f.open(QIODevice::ReadOnly)) return QJsonObject{};
      return QJsonDocument::fromJson(f.readAll()).object();
    };
    const QJsonObject projected = run("projected"), exact = run("surface-exact");
    QVERIFY(!projected.isEmpty() && !exact.isEmpty());
    QVERIFY(exact["min_curve_distance"].toDouble() > exact["d_min"].toDouble());
    QVERIFY(projected["min_curve_distance"].toDouble() > projected["d_min"].toDouble());
    const double a = projected["energy"].toArray().last().toDouble(), b = exact["energy"].toArray().last().toDouble();
    QVERIFY(a != b);
    QVERIFY(b < exact["energy"].toArray().first().toDouble());
  }

  void refusesBadOptions() {
    const Run model = cli({"pack-sphere", "--curves", "3", "--hessian", "newton"});
    QCOMPARE(model.exitCode, 2);
    QVERIFY(model.err.contains("--hessian must be 'projected' or 'surface-exact', not 'newton'"));
    QCOMPARE(cli({"pack-sphere"}).exitCode, 2);  // --curves is required
    QCOMPARE(cli({"pack-sphere", "--curves", "many"}).exitCode, 2);
    const Run none = cli({"pack-sphere", "--curves", "0"});
    QCOMPARE(none.exitCode, 1);
    QVERIFY(none.err.contains("at least one curve"));
    const Run rod = cli({"pack-sphere", "--curves", "3", "--rod-radius", "-1"});
    QCOMPARE(rod.exitCode, 1);
    QVERIFY(rod.err.contains("rod radius"));
    QCOMPARE(cli({"pack-sphere", "--curves", "3", "--d-max", "0.001"}).exitCode, 1);  // below d_min
    QCOMPARE(cli({"pack-sphere", "--help"}).exitCode, 0);
  }
};

QTEST_GUILESS_MAIN(PackSphereCliTest)
#include "pack_sphere_cli_test.moc"
