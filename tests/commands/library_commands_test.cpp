// Library edits on the Document: each undoes to the exact previous library and redoes to the
// exact edited one; a drag is one undo step; bad requests change nothing.
#include "commands/document.h"
#include "core/library/presets.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <functional>
#include <gtest/gtest.h>

using cw::commands::Document;
using cw::core::CurveLibrary;
using cw::core::SplineType;
using Eigen::Vector2d;

namespace {

/** Applies an edit and checks that it changed the library, that undo restores the library
 *  before it and redo the library after it, exactly, with one undo step. */
void expectUndoable(Document& doc, const std::function<void()>& edit, const char* what) {
  const CurveLibrary before = doc.library();
  const int steps = doc.undoStack()->count();
  edit();
  const CurveLibrary after = doc.library();
  EXPECT_FALSE(after == before) << what << ": the edit changed nothing";
  EXPECT_EQ(doc.undoStack()->count(), steps + 1) << what;
  doc.undoStack()->undo();
  EXPECT_TRUE(doc.library() == before) << what << ": undo";
  doc.undoStack()->redo();
  EXPECT_TRUE(doc.library() == after) << what << ": redo";
}

Document& withPresets(Document& doc) {
  doc.addPresetCurve("Heart");
  doc.addPresetCurve("Wave");
  doc.addPresetCurve("Circle");
  return doc;
}

}  // namespace

TEST(LibraryCommands, EveryEditUndoesAndRedoesExactly) {
  Document doc;
  expectUndoable(doc, [&] { doc.addPresetCurve("Heart"); }, "add preset");
  expectUndoable(doc, [&] { doc.addPresetCurve("Wave"); }, "add second preset");
  expectUndoable(doc, [&] { doc.duplicateLibraryCurve(0); }, "duplicate");
  EXPECT_EQ(doc.library().curves[1].name, "Heart copy");
  expectUndoable(doc, [&] { doc.renameLibraryCurve(1, "Big heart"); }, "rename");
  expectUndoable(doc, [&] { doc.moveLibraryCurve(2, 0); }, "reorder");
  EXPECT_EQ(doc.library().curves[0].name, "Wave");
  expectUndoable(doc, [&] { doc.addControlPoint(0, {2, 0.5}); }, "add point");
  EXPECT_EQ(doc.library().curves[0].controlPoints.back(), Vector2d(2, 0.5));
  expectUndoable(doc, [&] { doc.insertControlPoint(0, 1, {0.05, 0.3}); }, "insert point");
  EXPECT_EQ(doc.library().curves[0].controlPoints[1], Vector2d(0.05, 0.3));
  expectUndoable(doc, [&] { doc.moveControlPoint(0, 2, {0.1, -0.2}, 1); }, "move point");
  expectUndoable(doc, [&] { doc.deleteControlPoint(0, 3); }, "delete point");
  expectUndoable(doc, [&] { doc.setCurveClosed(0, true); }, "close");
  expectUndoable(doc, [&] { doc.setCurveSplineType(0, SplineType::BSpline); }, "spline type");
  expectUndoable(doc, [&] { doc.setCurveSampleCount(0, 80); }, "sample count");
  expectUndoable(doc, [&] { doc.deleteLibraryCurve(1); }, "delete curve");
  EXPECT_EQ(doc.library().size(), 2);

  // Undo everything: back to an empty library; redo everything: the same final library.
  const CurveLibrary final = doc.library();
  while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
  EXPECT_TRUE(doc.library().empty());
  while (doc.undoStack()->canRedo()) doc.undoStack()->redo();
  EXPECT_TRUE(doc.library() == final);
}

TEST(LibraryCommands, ADragIsOneUndoStep) {
  Document doc;
  withPresets(doc);
  const CurveLibrary before = doc.library();
  const int steps = doc.undoStack()->count();
  for (int i = 1; i <= 25; ++i) doc.moveControlPoint(0, 3, {0.01 * i, -0.02 * i}, 7);
  EXPECT_EQ(doc.undoStack()->count(), steps + 1);
  EXPECT_EQ(doc.library().curves[0].controlPoints[3], Vector2d(0.25, -0.5));
  doc.undoStack()->undo();
  EXPECT_TRUE(doc.library() == before);
  doc.undoStack()->redo();
  EXPECT_EQ(doc.library().curves[0].controlPoints[3], Vector2d(0.25, -0.5));

  // A new drag (new serial) of the same point, and a drag of another point, are new steps.
  doc.moveControlPoint(0, 3, {0.3, 0.3}, 8);
  doc.moveControlPoint(0, 4, {0.3, 0.3}, 8);
  EXPECT_EQ(doc.undoStack()->count(), steps + 3);
  doc.undoStack()->undo();
  doc.undoStack()->undo();
  EXPECT_EQ(doc.library().curves[0].controlPoints[3], Vector2d(0.25, -0.5));
}

TEST(LibraryCommands, NarrowSignals) {
  Document doc;
  QSignalSpy reset(&doc, &Document::libraryReset);
  QSignalSpy changed(&doc, &Document::libraryChanged);
  withPresets(doc);
  EXPECT_EQ(reset.count(), 3);
  EXPECT_EQ(changed.count(), 0);
  doc.moveControlPoint(2, 0, {0.4, 0.4}, 1);
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.takeFirst().at(0).toInt(), 2);
  EXPECT_EQ(reset.count(), 3);
  doc.moveLibraryCurve(0, 2);
  EXPECT_EQ(reset.count(), 4);
}

TEST(LibraryCommands, BadRequestsChangeNothing) {
  Document doc;
  withPresets(doc);
  const CurveLibrary before = doc.library();
  const int steps = doc.undoStack()->count();
  EXPECT_THROW(doc.moveControlPoint(5, 0, {0, 0}, 1), cw::core::InputError);
  EXPECT_THROW(doc.moveControlPoint(0, 999, {0, 0}, 1), cw::core::InputError);
  EXPECT_THROW(doc.addControlPoint(0, {std::nan(""), 0}), cw::core::InputError);
  EXPECT_THROW(doc.insertControlPoint(0, -1, {0, 0}), cw::core::InputError);
  EXPECT_THROW(doc.setCurveSampleCount(0, 2), cw::core::InputError);
  EXPECT_THROW(doc.renameLibraryCurve(0, "Wave"), cw::core::InputError);
  EXPECT_THROW(doc.renameLibraryCurve(0, "  "), cw::core::InputError);
  EXPECT_THROW(doc.addPresetCurve("Spirograph"), cw::core::InputError);
  EXPECT_THROW(doc.deleteLibraryCurve(-1), cw::core::InputError);
  EXPECT_THROW(doc.importSvgCurves(QString::fromStdString(cw::test::dataFile("svg/no_shapes.svg"))),
               cw::core::InputError);
  EXPECT_THROW(doc.importSvgCurves(QString::fromStdString(cw::test::dataFile("svg/not_svg.svg"))),
               cw::core::InputError);
  EXPECT_TRUE(doc.library() == before);
  EXPECT_EQ(doc.undoStack()->count(), steps);
}

TEST(LibraryCommands, SvgWithABrokenPathImportsWhatCameBeforeInOneStep) {
  Document doc;
  withPresets(doc);
  const int before = doc.library().size();
  const int steps = doc.undoStack()->count();
  QStringList warnings;
  const QStringList added =
      doc.importSvgCurves(QString::fromStdString(cw::test::dataFile("svg/bad_number.svg")), &warnings);
  EXPECT_EQ(added, QStringList{"good"});
  ASSERT_FALSE(warnings.isEmpty());
  EXPECT_TRUE(warnings.front().contains("broken")) << warnings.front().toStdString();
  EXPECT_EQ(doc.undoStack()->count(), steps + 1);
  doc.undoStack()->undo();
  EXPECT_EQ(doc.library().size(), before);
}

TEST(LibraryCommands, SvgImportIsOneStepWithUniqueNames) {
  Document doc;
  const QString svg = QString::fromStdString(cw::test::dataFile("svg/inkscape_like.svg"));
  const QStringList first = doc.importSvgCurves(svg);
  EXPECT_EQ(first, (QStringList{"Scroll", "arch", "bay"}));
  const QStringList second = doc.importSvgCurves(svg);
  EXPECT_EQ(second, (QStringList{"Scroll 2", "arch 2", "bay 2"}));
  EXPECT_EQ(doc.library().size(), 6);
  doc.undoStack()->undo();
  EXPECT_EQ(doc.library().size(), 3);
}

TEST(LibraryCommands, LibraryFilesExportAndImport) {
  QTemporaryDir dir;
  Document doc;
  withPresets(doc);
  const QString path = dir.filePath("shared.cwlib");
  doc.exportLibraryFile(path);
  Document other;
  other.addPresetCurve("Heart");
  EXPECT_EQ(other.importLibraryFile(path), (QStringList{"Heart 2", "Wave", "Circle"}));
  EXPECT_EQ(other.library().curves[1].controlPoints, doc.library().curves[0].controlPoints);
  other.undoStack()->undo();
  EXPECT_EQ(other.library().size(), 1);
}

TEST(LibraryCommands, ProjectSaveAndOpenKeepTheLibrary) {
  QTemporaryDir dir;
  Document doc;
  doc.importMesh(QString::fromStdString(cw::test::sampleFile("icosphere.obj")));
  withPresets(doc);
  doc.moveControlPoint(1, 2, {0.123456789, -0.987654321}, 3);
  const QString path = dir.filePath("p.cwk");
  doc.save(path);
  Document back;
  QSignalSpy reset(&back, &Document::documentReset);
  back.open(path);
  EXPECT_EQ(reset.count(), 1);
  EXPECT_TRUE(back.library() == doc.library());
}
