// curvework-cli analyze and probe: scripts compare designs with them, so their JSON keys and exit
// codes are an interface.
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>

#include "tests/app/cli_runner.h"

namespace {

using Run = cw::test::CliRun;

Run cli(const QStringList& args) { return cw::test::runCli(args); }

}  // namespace

class AnalysisCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_;

private slots:
  void initTestCase() {
    // A small packing: thirteen circles grown until they touch, so contacts fuse them.
    project_ = dir_.filePath("pack.cwk");
    const Run r = cli({"pack-sphere", "--curves", "13", "--iterations", "200", "--out", project_});
    QCOMPARE(r.exitCode, 0);
  }

  void analyzeReportsModesVirtualEdgesAndWeakSpots() {
    const QString out = dir_.filePath("report.json");
    const Run r = cli({"analyze", project_, "--modes", "12", "--geodesics", "euclidean", "--out", out});
    QCOMPARE(r.exitCode, 0);
    QFile f(out);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
    const QJsonArray ev = j["eigenvalues"].toArray();
    QCOMPARE(ev.size(), 12);
    for (int i = 1; i < ev.size(); ++i) QVERIFY(ev[i].toDouble() >= ev[i - 1].toDouble());
    QVERIFY(ev[0].toDouble() > 0.0);
    QCOMPARE(j["frequencies_hz"].toArray().size(), 12);
    QCOMPARE(j["rigid_modes_excluded"].toInt(), 6);
    const QJsonArray comps = j["components"].toArray();
    QVERIFY(!comps.isEmpty());
    int analysed = 0;
    for (const auto& c : comps) analysed += c.toObject()["analysed"].toBool();
    QCOMPARE(analysed, 1);
    QVERIFY(j["model"].toObject()["fused_contacts"].toInt() > 0);
    const QJsonArray edges = j["virtual_edges"].toArray();
    QVERIFY(!edges.isEmpty());
    double peak = 0.0;
    for (const auto& e : edges) {
      const QJsonObject o = e.toObject();
      QVERIFY(o["geodesic_mm"].toDouble() >= o["length_mm"].toDouble());
      QVERIFY(o.contains("a") && o.contains("b") && o.contains("mode"));
      peak = std::max(peak, o["score"].toDouble());
    }
    QCOMPARE(j["peak_score"].toDouble(), peak);
    const QJsonArray spots = j["weak_spots"].toArray();
    QVERIFY(!spots.isEmpty());
    QCOMPARE(spots[0].toObject()["score"].toDouble(), peak);
    for (int i = 1; i < spots.size(); ++i)
      QVERIFY(spots[i].toObject()["score"].toDouble() <= spots[i - 1].toObject()["score"].toDouble());
    QVERIFY(spots[0].toObject()["connection"].toObject().contains("t_a"));
  }

  void analyzePrintsToStdoutWithoutOut() {
    const Run r = cli({"analyze", project_, "--modes", "4", "--geodesics", "euclidean"});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(QJsonDocument::fromJson(r.out).object()["eigenvalues"].toArray().size(), 4);
  }

  void analyzeTakesWhatTheProjectRemembersUnlessAnOptionSaysOtherwise() {
    // The project as the workstation saves it after a run: its analysis settings kept.
    QFile in(project_);
    QVERIFY(in.open(QIODevice::ReadOnly));
    QJsonObject project = QJsonDocument::fromJson(in.readAll()).object();
    project["settings"] = QJsonObject{{"analysis", QJsonObject{{"search_radius_mm", 4.5}, {"mode_count", 5},
                                                               {"youngs_modulus_mpa", 3500.0}, {"poisson_ratio", 0.36},
                                                               {"density_g_per_cm3", 1.24}, {"rod_radius_mm", 0.3}}}};
    const QString remembered = dir_.filePath("remembered.cwk");
    QFile out(remembered);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(QJsonDocument(project).toJson());
    out.close();

    const Run r = cli({"analyze", remembered, "--geodesics", "euclidean"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    const QJsonObject model = j["model"].toObject();
    QCOMPARE(model["youngs_modulus_mpa"].toDouble(), 3500.0);
    QCOMPARE(model["poisson_ratio"].toDouble(), 0.36);
    QCOMPARE(model["density_g_per_cm3"].toDouble(), 1.24);
    QCOMPARE(model["rod_radius_mm"].toDouble(), 0.3);
    QCOMPARE(j["search_radius_mm"].toDouble(), 4.5);
    const QJsonArray base = j["eigenvalues"].toArray();
    QCOMPARE(base.size(), 5);

    // An option wins: twice the stiffness at the same density and Poisson ratio doubles every
    // eigenvalue (K is linear in E, M does not change).
    const Run stiff = cli({"analyze", remembered, "--geodesics", "euclidean", "--youngs-modulus", "7000", "--modes", "3"});
    QCOMPARE(stiff.exitCode, 0);
    const QJsonObject k = QJsonDocument::fromJson(stiff.out).object();
    QCOMPARE(k["model"].toObject()["youngs_modulus_mpa"].toDouble(), 7000.0);
    QCOMPARE(k["model"].toObject()["rod_radius_mm"].toDouble(), 0.3);
    const QJsonArray doubled = k["eigenvalues"].toArray();
    QCOMPARE(doubled.size(), 3);
    for (int i = 0; i < 3; ++i)
      QVERIFY2(std::abs(doubled[i].toDouble() / base[i].toDouble() - 2.0) < 1e-6, qPrintable(QString::number(i)));
  }

  void probeReportsAveragePeakAndPeak() {
    const Run r = cli({"probe", project_, "--loads", "3", "--force", "0.01", "--geodesics", "euclidean"});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(j["loads"].toInt(), 3);
    const QJsonArray samples = j["samples"].toArray();
    QCOMPARE(samples.size(), 3);
    double sum = 0.0, peak = 0.0;
    for (const auto& s : samples) {
      sum += s.toObject()["peak"].toDouble();
      peak = std::max(peak, s.toObject()["peak"].toDouble());
    }
    QVERIFY(peak > 0.0);
    QCOMPARE(j["peak"].toDouble(), peak);
    QVERIFY(qAbs(j["average_peak"].toDouble() - sum / 3.0) <= 1e-12 * peak);
    QVERIFY(j["supports"].toInt() > 0);
  }

  void probeThreadsDoNotChangeTheReport() {
    const QStringList args{"probe", project_, "--loads", "4", "--force", "0.01", "--geodesics", "euclidean"};
    const Run one = cli(args + QStringList{"--threads", "1"});
    const Run three = cli(args + QStringList{"--threads", "3"});
    QCOMPARE(one.exitCode, 0);
    QCOMPARE(three.exitCode, 0);
    QCOMPARE(QJsonDocument::fromJson(one.out).object()["loads"].toInt(), 4);
    QCOMPARE(three.out, one.out);  // byte for byte
  }

  void probeRejectsBadThreadCounts_data() {
    QTest::addColumn<QString>("value");
    QTest::addColumn<QString>("message");
    QTest::newRow("zero") << "0" << "curvework-cli probe: --threads must be at least 1, not 0\n";
    QTest::newRow("negative") << "-2" << "curvework-cli probe: --threads must be at least 1, not -2\n";
    QTest::newRow("not a number") << "many" << "curvework-cli probe: --threads must be an integer\n";
  }
  void probeRejectsBadThreadCounts() {
    QFETCH(QString, value);
    QFETCH(QString, message);
    const Run r = cli({"probe", project_, "--threads", value});
    QCOMPARE(r.exitCode, 2);
    QCOMPARE(QString::fromUtf8(r.err), message);
    QVERIFY(r.out.isEmpty());
  }

  void probeSupportFractionHoldsMoreOfTheModel() {
    const QStringList args{"probe", project_, "--loads", "2", "--force", "0.01", "--geodesics", "euclidean"};
    const Run low = cli(args);
    const Run high = cli(args + QStringList{"--support-fraction", "0.5"});
    QCOMPARE(low.exitCode, 0);
    QCOMPARE(high.exitCode, 0);
    const int lowCount = QJsonDocument::fromJson(low.out).object()["supports"].toInt();
    const int highCount = QJsonDocument::fromJson(high.out).object()["supports"].toInt();
    QVERIFY2(highCount > 2 * lowCount, qPrintable(QStringLiteral("%1 vs %2").arg(highCount).arg(lowCount)));
    for (const QString bad : {"0", "1.5", "-0.1"}) {
      const Run r = cli({"probe", project_, "--support-fraction", bad});
      QCOMPARE(r.exitCode, 2);
      QVERIFY2(QString::fromUtf8(r.err).startsWith("curvework-cli probe: --support-fraction must lie in (0, 1]"),
               r.err.constData());
      QVERIFY(r.out.isEmpty());
    }
  }

  void probeHelpNamesThreads() {
    const Run r = cli({"probe", "--help"});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("--threads <N>"));
  }

  // The default geodesics (the heat method, sources in blocks) against the reference (CGAL's
  // heat method, one source at a time): the same virtual edges with the same scores within 1%.
  void defaultGeodesicsMatchTheReference() {
    QJsonObject reports[2];
    const QStringList kinds{"heat-global", "heat"};
    for (int k = 0; k < 2; ++k) {
      const QString out = dir_.filePath(kinds[k] + ".json");
      const Run r = cli({"analyze", project_, "--modes", "6", "--geodesics", kinds[k], "--out", out});
      QCOMPARE(r.exitCode, 0);
      QFile f(out);
      QVERIFY(f.open(QIODevice::ReadOnly));
      reports[k] = QJsonDocument::fromJson(f.readAll()).object();
    }
    const QJsonArray ref = reports[0]["virtual_edges"].toArray(), got = reports[1]["virtual_edges"].toArray();
    QVERIFY(ref.size() > 50);
    QCOMPARE(got.size(), ref.size());
    int curved = 0;  // edges whose geodesic is longer than their chord: where the method matters
    for (int e = 0; e < ref.size(); ++e) {
      const QJsonObject a = ref[e].toObject(), b = got[e].toObject();
      QCOMPARE(b["a"].toObject(), a["a"].toObject());
      QVERIFY(std::abs(b["geodesic_mm"].toDouble() - a["geodesic_mm"].toDouble()) <= 0.01 * a["geodesic_mm"].toDouble());
      QVERIFY(std::abs(b["score"].toDouble() - a["score"].toDouble()) <= 0.01 * std::abs(a["score"].toDouble()));
      curved += a["geodesic_mm"].toDouble() > 1.001 * a["length_mm"].toDouble();
    }
    QVERIFY(curved > 10);
  }

  // Any thread count gives the same report, byte for byte.
  void theReportDoesNotDependOnTheThreads() {
    QByteArray reports[2];
    const QStringList threads{"1", "3"};
    for (int k = 0; k < 2; ++k) {
      const QString out = dir_.filePath("threads" + threads[k] + ".json");
      const Run r = cli({"analyze", project_, "--modes", "6", "--threads", threads[k], "--out", out});
      QCOMPARE(r.exitCode, 0);
      QFile f(out);
      QVERIFY(f.open(QIODevice::ReadOnly));
      reports[k] = f.readAll();
    }
    QVERIFY(reports[0].size() > 1000);
    QCOMPARE(reports[1], reports[0]);
  }

  void badInputExitsWithOneLine_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<int>("code");
    QTest::newRow("missing project") << QStringList{"analyze", dir_.filePath("missing.cwk")} << 1;
    QTest::newRow("no curves") << QStringList{"analyze", QStringLiteral(CURVEWORK_RESOURCES_DIR "/samples/icosphere.obj")} << 1;
    QTest::newRow("bad radius") << QStringList{"analyze", project_, "--radius", "wide"} << 2;
    QTest::newRow("bad geodesics") << QStringList{"analyze", project_, "--geodesics", "straight"} << 2;
    QTest::newRow("no threads") << QStringList{"analyze", project_, "--threads", "0"} << 2;
    QTest::newRow("negative force") << QStringList{"probe", project_, "--force", "-1"} << 1;
    QTest::newRow("bad axis") << QStringList{"probe", project_, "--up", "w"} << 2;
  }
  void badInputExitsWithOneLine() {
    QFETCH(QStringList, args);
    QFETCH(int, code);
    const Run r = cli(args);
    QCOMPARE(r.exitCode, code);
    QCOMPARE(r.err.count('\n'), 1);
  }
};

QTEST_GUILESS_MAIN(AnalysisCliTest)
#include "analysis_cli_test.moc"
