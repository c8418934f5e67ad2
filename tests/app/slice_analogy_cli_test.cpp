// curvework-cli slice-analogy: a mesh or project in, the reshaped mesh (or project) out, by
// the shipped example pairs; bad requests refused with nothing written.
#include "core/analogy/region_file.h"
#include "core/analogy/slice_analogy.h"
#include "core/library/svg_io.h"
#include "core/mesh/loop_refine.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_validation.h"
#include "core/project/project.h"
#include "tests/app/cli_runner.h"
#include "tests/test_paths.h"

#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <fstream>

namespace {

using Run = cw::test::CliRun;
Run cli(const QStringList& args) { return cw::test::runCli(args); }

QString example(const char* file) { return QString(CURVEWORK_RESOURCES_DIR) + "/examples/" + file; }
QString sample(const char* file) { return QString::fromStdString(cw::test::sampleFile(file)); }

}  // namespace

class SliceAnalogyCliTest : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

private slots:
  void theIdentityPairWritesTheRefinedMeshUnchanged() {
    const QString out = dir_.filePath("same.obj");
    const Run r = cli({"slice-analogy", sample("bunny.obj"), "--example", example("spikes-A.svg"), example("spikes-A.svg"),
                       "--planes", "parallel:x:10", "--level", "1", "--out", out});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QVERIFY2(r.out.contains("\"moved\": 0"), r.out.constData());
    const cw::core::ControlMesh back = cw::core::importMesh(out.toStdString()).mesh;
    const cw::core::ControlMesh refined = cw::core::loopRefine(cw::core::importMesh(cw::test::sampleFile("bunny.obj")).mesh, 1);
    QCOMPARE(back.vertexCount(), refined.vertexCount());
    QVERIFY((back.vertices - refined.vertices).cwiseAbs().maxCoeff() < 1e-6);  // as the OBJ writes them
  }

  void spikesInAPaintedRegionMoveOnlyIt() {
    const cw::core::ControlMesh bunny = cw::core::importMesh(cw::test::sampleFile("bunny.obj")).mesh;
    std::vector<char> top;
    for (int v = 0; v < bunny.vertexCount(); ++v) top.push_back(bunny.vertices(v, 1) > 6);  // the ears
    const QString region = dir_.filePath("ears.json"), out = dir_.filePath("spiky.obj");
    std::ofstream(region.toStdString()) << cw::core::regionToJson(top);
    const Run r = cli({"slice-analogy", sample("bunny.obj"), "--example", example("spikes-A.svg"), example("spikes-A2.svg"),
                       "--planes", "parallel:x:16", "--planes", "parallel:z:16", "--level", "1", "--example-length", "6",
                       "--region", region, "--out", out});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    qInfo("%s", r.out.trimmed().constData());
    const cw::core::ControlMesh back = cw::core::importMesh(out.toStdString()).mesh;
    const cw::core::ControlMesh refined = cw::core::loopRefine(bunny, 1);
    const std::vector<char> inside = cw::core::refineRegion(bunny, top, 1);
    int moved = 0;
    for (int v = 0; v < refined.vertexCount(); ++v) {
      const double d = (back.vertices.row(v) - refined.vertices.row(v)).norm();
      if (!inside[static_cast<std::size_t>(v)]) QVERIFY2(d < 1e-6, qPrintable(QString("vertex %1 moved by %2").arg(v).arg(d)));
      moved += d > 1e-3;
    }
    QVERIFY2(moved > 200, qPrintable(QString::number(moved)));
    cw::core::validateControlMesh(back);
  }

  void aProjectKeepsItsNetworkOnTheReshapedSurface() {
    const QString out = dir_.filePath("smooth.cwk");
    const Run r = cli({"slice-analogy", sample("bunny-network.cwk"), "--example", example("smoothing-A.svg"),
                       example("smoothing-A2.svg"), "--planes", "rotating:y:12", "--level", "1", "--out", out});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const cw::core::Project before = cw::core::loadProject(cw::test::sampleFile("bunny-network.cwk"));
    const cw::core::Project after = cw::core::loadProject(out.toStdString());
    QCOMPARE(after.mesh.faceCount(), 4 * before.mesh.faceCount());
    QCOMPARE(after.network.curveCount(), before.network.curveCount());
    QVERIFY(after.network.curveCount() > 0);
    QCOMPARE(after.library.curves.size(), before.library.curves.size());
  }

  void badRequestsAreRefusedAndNothingWritten() {
    const QString out = dir_.filePath("never.obj"), a = example("spikes-A.svg"), a2 = example("spikes-A2.svg");
    const QString bunny = sample("bunny.obj");
    const auto refused = [&](const QStringList& args, int code, const char* says) {
      const Run r = cli(QStringList{"slice-analogy"} + args);
      QVERIFY2(r.exitCode == code, qPrintable(QString("%1: exit %2: %3").arg(args.join(' ')).arg(r.exitCode).arg(r.err.constData())));
      QVERIFY2(r.err.contains(says), r.err.constData());
      QVERIFY(!QFile::exists(out));
    };
    refused({bunny, "--example", a, "--planes", "parallel:x:4", "--out", out}, 2, "--example takes two files");
    refused({bunny, "--example", a, a2, "--out", out}, 2, "--planes FAMILY is required");
    refused({bunny, "--example", a, a2, "--planes", "spiral:x:4", "--out", out}, 1, "is not a slice family");
    refused({bunny, "--example", a, a2, "--planes", "parallel:x:4", "--radius", "0", "--out", out}, 2, "--radius must be positive");
    refused({bunny, "--example", a, a2, "--planes", "parallel:x:4", "--out", dir_.filePath("never.stl")}, 2, "an .obj or .cwk");
    cw::core::LibraryCurve few;
    few.name = "few";
    few.controlPoints = {{0, 0}, {1, 0}, {2, 0}};
    const QString fewFile = dir_.filePath("few.svg");
    cw::core::exportCurveSvg(few, fewFile.toStdString());
    refused({bunny, "--example", a, fewFile, "--planes", "parallel:x:4", "--out", out}, 1, "as many control points");
    const QString badRegion = dir_.filePath("bad.json");
    std::ofstream(badRegion.toStdString()) << "{\"vertices\": [0, 99999]}";
    refused({bunny, "--example", a, a2, "--planes", "parallel:x:4", "--region", badRegion, "--out", out}, 1,
            "region entry 1 (99999) is not a vertex index below 1839");
  }
};

QTEST_MAIN(SliceAnalogyCliTest)
#include "slice_analogy_cli_test.moc"
