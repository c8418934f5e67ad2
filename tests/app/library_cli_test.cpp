// curvework-cli library: scripts build and check libraries with it, so its files, JSON keys
// and exit codes are an interface.
#include "core/library/curve_library.h"
#include "core/library/presets.h"
#include "core/library/svg_io.h"
#include "core/mesh/sample_meshes.h"
#include "core/project/project.h"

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

QString svg(const char* name) { return QStringLiteral(CURVEWORK_TEST_DATA_DIR "/svg/") + name; }

}  // namespace

class LibraryCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

private slots:
  void presetsWritesEveryBuiltInCurve() {
    const QString out = dir_.filePath("presets.cwlib");
    const Run r = cli({"library", "presets", "--out", out});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.contains("10 curve(s)"));
    const cw::core::CurveLibrary lib = cw::core::loadLibrary(out.toStdString());
    QVERIFY(lib.curves == cw::core::allPresets());
  }

  void importSvgThenListGivesTheCurvesAsJson() {
    const QString out = dir_.filePath("inkscape.cwlib");
    QCOMPARE(cli({"library", "import-svg", svg("inkscape_like.svg"), "--out", out}).exitCode, 0);
    const Run r = cli({"library", "list", out});
    QCOMPARE(r.exitCode, 0);
    const QJsonObject j = QJsonDocument::fromJson(r.out).object();
    QCOMPARE(j["file"].toString(), QString("inkscape.cwlib"));
    const QJsonArray curves = j["curves"].toArray();
    QCOMPARE(curves.size(), 3);
    const auto expected = cw::core::importSvg(svg("inkscape_like.svg").toStdString());
    for (int i = 0; i < 3; ++i) {
      const QJsonObject c = curves[i].toObject();
      QCOMPARE(c["name"].toString().toStdString(), expected[static_cast<std::size_t>(i)].name);
      QCOMPARE(c["closed"].toBool(), expected[static_cast<std::size_t>(i)].closed);
      QCOMPARE(c["spline"].toString(), QString("catmull-rom"));
      QCOMPARE(c["sample_count"].toInt(), 39);
      const QJsonArray pts = c["control_points"].toArray();
      QCOMPARE(pts.size(), int(expected[static_cast<std::size_t>(i)].controlPoints.size()));
      QCOMPARE(pts[0].toArray()[0].toDouble(), expected[static_cast<std::size_t>(i)].controlPoints[0].x());
    }
  }

  void listReadsAProjectsEmbeddedLibrary() {
    cw::core::Project p;
    p.mesh = cw::core::makeIcosphere(1);
    p.library.curves = {cw::core::makePreset("Wave"), cw::core::makePreset("Heart")};
    const QString path = dir_.filePath("p.cwk");
    cw::core::saveProject(p, path.toStdString());
    const Run r = cli({"library", "list", path});
    QCOMPARE(r.exitCode, 0);
    const QJsonArray curves = QJsonDocument::fromJson(r.out).object()["curves"].toArray();
    QCOMPARE(curves.size(), 2);
    QCOMPARE(curves[1].toObject()["name"].toString(), QString("Heart"));
    QCOMPARE(curves[0].toObject()["closed"].toBool(), false);
  }

  void aBadPathIsKeptInPartWithAWarningUnlessStrict() {
    const QString out = dir_.filePath("partial.cwlib");
    const Run r = cli({"library", "import-svg", svg("bad_number.svg"), "--out", out});
    QCOMPARE(r.exitCode, 0);
    QVERIFY2(r.err.contains("warning: <path id=\"broken\"> (line 4): d: expected a number"), r.err.constData());
    const Run listed = cli({"library", "list", out});
    QVERIFY(listed.out.contains("\"good\""));
  }

  void badInputFailsWithOneLineAndWritesNothing() {
    const QString out = dir_.filePath("bad.cwlib");
    const Run r = cli({"library", "import-svg", svg("bad_number.svg"), "--strict", "--out", out});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("<path id=\"broken\"> (line 4)"));
    QVERIFY(r.err.contains("at character 14"));
    QCOMPARE(r.err.count('\n'), 1);
    QVERIFY(!QFile::exists(out));
    QCOMPARE(cli({"library", "import-svg", svg("inkscape_like.svg")}).exitCode, 1);  // --out missing
    QCOMPARE(cli({"library", "list", dir_.filePath("missing.cwlib")}).exitCode, 1);
    QCOMPARE(cli({"library", "frobnicate"}).exitCode, 2);
    QCOMPARE(cli({"library"}).exitCode, 2);
    QCOMPARE(cli({"library", "list", "--help"}).exitCode, 0);
  }
};

QTEST_GUILESS_MAIN(LibraryCliTest)
#include "library_cli_test.moc"
