#include "commands/document.h"
#include "core/mesh/sample_meshes.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <gtest/gtest.h>

#include <QUndoStack>
#include <memory>

using cw::commands::Document;

TEST(Document, DestroyingItSignalsNoObserver) {
  // The undo stack clears itself as the document goes; its observers must not hear of it, since
  // the document they would ask is half destroyed by then.
  auto doc = std::make_unique<Document>();
  doc->addPresetCurve("Circle");
  ASSERT_EQ(doc->undoStack()->count(), 1);
  int calls = 0;
  QObject::connect(doc->undoStack(), &QUndoStack::indexChanged, [&calls] { ++calls; });
  QObject::connect(doc->undoStack(), &QUndoStack::cleanChanged, [&calls] { ++calls; });
  doc.reset();
  EXPECT_EQ(calls, 0);
}

TEST(Document, ImportUndoRedoRestoresExactly) {
  Document doc;
  const cw::core::Project initial = doc.project();
  QSignalSpy meshSpy(&doc, &Document::meshChanged);
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const cw::core::Project imported = doc.project();
  EXPECT_EQ(imported.mesh.vertexCount(), 1839);
  EXPECT_EQ(imported.meshSource, "bunny.obj");
  EXPECT_TRUE(doc.isModified());
  EXPECT_EQ(doc.undoStack()->count(), 1);

  doc.undoStack()->undo();
  EXPECT_TRUE(doc.project() == initial);
  EXPECT_FALSE(doc.isModified());
  doc.undoStack()->redo();
  EXPECT_TRUE(doc.project() == imported);
  EXPECT_EQ(meshSpy.count(), 3);  // import, undo, redo: one narrow signal each
}

TEST(Document, SecondImportUndoesBackToTheFirstMesh) {
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const cw::core::Project bunny = doc.project();
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("torus.obj")));
  EXPECT_EQ(doc.project().meshSource, "torus.obj");
  doc.undoStack()->undo();
  EXPECT_TRUE(doc.project() == bunny);
}

TEST(Document, FailedImportChangesNothing) {
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const cw::core::Project before = doc.project();
  QSignalSpy meshSpy(&doc, &Document::meshChanged);
  EXPECT_THROW(doc.importMesh(QString::fromStdString(cw::test::dataFile("bad_meshes/nonmanifold_edge.obj"))),
               cw::core::InputError);
  EXPECT_TRUE(doc.project() == before);
  EXPECT_EQ(doc.undoStack()->count(), 1);
  EXPECT_EQ(meshSpy.count(), 0);
}

TEST(Document, ParametersAreUndoableAndValidated) {
  Document doc;
  cw::core::ProjectParameters p = doc.project().parameters;
  p.rodRadius = 0.02;
  doc.setParameters(p);
  EXPECT_EQ(doc.project().parameters.rodRadius, 0.02);
  doc.undoStack()->undo();
  EXPECT_EQ(doc.project().parameters.rodRadius, cw::core::ProjectParameters{}.rodRadius);
  p.rodRadius = std::nan("");
  EXPECT_THROW(doc.setParameters(p), cw::core::InputError);
  EXPECT_EQ(doc.undoStack()->count(), 1);  // the rejected edit pushed nothing
}

TEST(Document, SaveMarksCleanAndOpenRestoresTheSameProject) {
  QTemporaryDir dir;
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const QString path = dir.filePath("bunny.cwk");
  doc.save(path);
  EXPECT_FALSE(doc.isModified());
  EXPECT_EQ(doc.displayName(), "bunny.cwk");

  Document other;
  QSignalSpy resetSpy(&other, &Document::documentReset);
  other.open(path);
  EXPECT_TRUE(other.project() == doc.project());
  EXPECT_EQ(resetSpy.count(), 1);
  EXPECT_FALSE(other.isModified());
  EXPECT_EQ(other.undoStack()->count(), 0);
}

TEST(Document, FailedOpenKeepsTheCurrentProject) {
  QTemporaryDir dir;
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const cw::core::Project before = doc.project();
  QFile bad(dir.filePath("bad.cwk"));
  ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
  bad.write("{ not json");
  bad.close();
  EXPECT_THROW(doc.open(bad.fileName()), cw::core::InputError);
  EXPECT_TRUE(doc.project() == before);
  EXPECT_EQ(doc.undoStack()->count(), 1);
}

TEST(Document, AnalysisSettingsAreKeptAsAChangeToSaveButNotAnUndoStep) {
  Document doc;
  QSignalSpy modified(&doc, &Document::modifiedChanged);
  cw::core::AnalysisParameters a;
  a.modeCount = 9;
  a.youngsModulusMpa = 3500;
  doc.setAnalysisSettings(a);
  ASSERT_TRUE(doc.settings().analysis);
  EXPECT_TRUE(*doc.settings().analysis == a);
  EXPECT_TRUE(doc.isModified());
  EXPECT_EQ(doc.undoStack()->count(), 0);
  EXPECT_EQ(modified.count(), 1);
  // The same values again change nothing; invalid ones are refused with nothing changed.
  doc.setAnalysisSettings(a);
  EXPECT_EQ(modified.count(), 1);
  cw::core::AnalysisParameters bad = a;
  bad.poissonRatio = 0.7;
  EXPECT_THROW(doc.setAnalysisSettings(bad), cw::core::InputError);
  EXPECT_TRUE(*doc.settings().analysis == a);

  QTemporaryDir dir;
  const QString path = dir.filePath("analysed.cwk");
  doc.save(path);
  EXPECT_FALSE(doc.isModified());
  Document other;
  other.open(path);
  ASSERT_TRUE(other.settings().analysis);
  EXPECT_TRUE(*other.settings().analysis == a);
}

TEST(Document, TheCameraIsCollectedBeforeEverySaveWithoutMarkingAChange) {
  Document doc;
  cw::core::CameraView seen;
  seen.position = {3, 2, 1};
  // A view hands its camera in when asked, directly, before the file is written.
  QObject::connect(&doc, &Document::aboutToWrite, [&doc, &seen] { doc.setCameraView(seen); });
  QTemporaryDir dir;
  const QString path = dir.filePath("camera.cwk");
  doc.save(path);
  EXPECT_FALSE(doc.isModified());
  EXPECT_TRUE(cw::core::loadProject(path.toStdString()).settings.camera == seen);
  cw::core::CameraView bad;
  bad.viewUp = {0, 0, -1};  // along the view direction
  EXPECT_THROW(doc.setCameraView(bad), cw::core::InputError);
  EXPECT_TRUE(doc.settings().camera == seen);
}

TEST(Document, ANewSurfaceStartsWithThePreferredPrintedRodRadius) {
  // The printed radius at the printed size, to two significant digits; 0.25 mm is 0.25% of the
  // default 100 mm.
  EXPECT_DOUBLE_EQ(Document::defaultRodRadius(2.0, 100.0, 0.25), 0.005);
  EXPECT_DOUBLE_EQ(Document::defaultRodRadius(3.0, 60.0, 0.4), 0.02);
  EXPECT_DOUBLE_EQ(Document::defaultRodRadius(1.0, 100.0, 0.333), 0.0033);
  Document doc;
  EXPECT_THROW(doc.setDefaultRodRadiusMm(0.0), cw::core::InputError);
  EXPECT_THROW(doc.setDefaultRodRadiusMm(std::nan("")), cw::core::InputError);
  EXPECT_DOUBLE_EQ(doc.defaultRodRadiusMm(), cw::core::kDefaultPrintedRodRadiusMm);
  doc.setDefaultRodRadiusMm(0.8);
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("bunny.obj")));
  const auto& v = doc.mesh().vertices;
  const double diagonal = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
  const double printedSize = doc.project().parameters.modelSizeMm;
  EXPECT_DOUBLE_EQ(doc.project().parameters.rodRadius, Document::defaultRodRadius(diagonal, printedSize, 0.8));
  EXPECT_NEAR(doc.project().parameters.rodRadius * printedSize / diagonal, 0.8, 0.8 * 0.05);  // 2 digits
}

TEST(Document, AdoptingAProjectKeepsTheSurfaceBuiltForItAndRefusesAnotherOne) {
  const cw::core::Project bunny = cw::core::loadProject(std::string(CURVEWORK_RESOURCES_DIR) + "/samples/bunny-network.cwk");
  const auto built = std::make_shared<const cw::core::LimitSurface>(bunny.mesh);
  Document doc;
  QSignalSpy reset(&doc, &Document::documentReset);
  const auto other = std::make_shared<const cw::core::LimitSurface>(cw::core::makeIcosphere(1));
  EXPECT_THROW(doc.adoptProject(bunny, other, "bunny-network.cwk"), cw::core::InputError);
  EXPECT_EQ(reset.count(), 0);
  EXPECT_TRUE(doc.mesh().empty());
  doc.adoptProject(bunny, built, "bunny-network.cwk");
  EXPECT_EQ(reset.count(), 1);
  EXPECT_EQ(doc.surface(), built);  // not built again
  EXPECT_TRUE(doc.project() == bunny);
  EXPECT_FALSE(doc.isModified());
  EXPECT_TRUE(doc.filePath().endsWith("bunny-network.cwk"));
}

TEST(Document, UndoAndRedoOfAnImportSwapSurfacesInsteadOfBuildingThem) {
  Document doc;
  const QString bunnyPath = QString::fromStdString(cw::test::sampleFile("bunny.obj"));
  const QString torusPath = QString::fromStdString(cw::test::sampleFile("torus.obj"));
  cw::core::MeshImportResult bunny = cw::core::importMesh(bunnyPath.toStdString());
  const auto bunnySurface = std::make_shared<const cw::core::LimitSurface>(bunny.mesh);
  cw::core::MeshImportResult torus = cw::core::importMesh(torusPath.toStdString());
  EXPECT_THROW(doc.importMeshResult(torus, torusPath, bunnySurface, false), cw::core::InputError);
  EXPECT_EQ(doc.undoStack()->count(), 0);
  doc.importMeshResult(std::move(bunny), bunnyPath, bunnySurface, false);
  EXPECT_EQ(doc.surface(), bunnySurface);
  const auto torusSurface = std::make_shared<const cw::core::LimitSurface>(torus.mesh);
  doc.importMeshResult(std::move(torus), torusPath, torusSurface, false);
  EXPECT_EQ(doc.surface(), torusSurface);
  doc.undoStack()->undo();
  EXPECT_EQ(doc.surface(), bunnySurface);  // the same object: nothing rebuilt
  EXPECT_EQ(doc.mesh().vertexCount(), 1839);
  doc.undoStack()->redo();
  EXPECT_EQ(doc.surface(), torusSurface);
  EXPECT_EQ(doc.project().meshSource, "torus.obj");
}

TEST(Document, NetworkChangesSayWhichCurvesMoved) {
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("icosphere.obj")));
  std::vector<cw::commands::NetworkChange> changes;
  QObject::connect(&doc, &Document::networkChanged,
                   [&changes](const cw::commands::NetworkChange& c) { changes.push_back(c); });
  cw::core::Network net = doc.network();
  std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int face = 0; face < 3; ++face) {
    cw::core::EmbeddedCurve curve;
    curve.rest = cw::core::makeRestShape(square, true);
    for (int i = 0; i < 4; ++i) curve.points.push_back({face, 0.2 + 0.05 * i, 0.2});
    net.addCurve(curve);
  }
  doc.setNetworkLive(net);  // three new curves
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_TRUE(changes.back().whole);

  const cw::core::Network before = doc.network();
  std::vector<cw::core::SurfacePoint> points = net.curve(2).points;
  points[0].v = 0.25;
  net.setCurveState(2, points, 1.0);
  doc.setNetworkLive(net);  // as a solver step moves a curve
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_FALSE(changes.back().whole);
  EXPECT_EQ(changes.back().moved, std::vector<int>{2});

  doc.commitNetworkEdit(before, "Move");  // the network as it already is: nothing moves
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_FALSE(changes.back().whole);
  EXPECT_TRUE(changes.back().moved.empty());
  doc.undoStack()->undo();  // moves it back
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_FALSE(changes.back().whole);
  EXPECT_EQ(changes.back().moved, std::vector<int>{2});

  net.setLocked(0, true);
  doc.setNetworkLive(net);
  EXPECT_TRUE(changes.back().whole);
}
