// Sketch actions on the Document: each is one undo step that undoes to the exact sketch before
// it and redoes to the exact one after; a live change (a drag) becomes one step on commit; an
// invalid sketch is refused and nothing changes.
#include "commands/document.h"
#include "core/sketch/sketch_edit.h"
#include "core/sketch/sketch_weave.h"
#include "core/util/input_error.h"

#include <QSignalSpy>
#include <functional>
#include <gtest/gtest.h>

using cw::commands::Document;
using namespace cw::core;

namespace {

std::vector<Eigen::Vector3d> line(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k <= 50; ++k) out.push_back(a + (b - a) * (k / 50.0) + Eigen::Vector3d(0, 0, 0.01 * std::sin(k * 0.3)));
  return out;
}

void expectUndoable(Document& doc, const std::function<Sketch(const Sketch&)>& action, const char* what) {
  const Sketch before = doc.sketch();
  const int steps = doc.undoStack()->count();
  doc.setSketch(action(before), what);
  const Sketch after = doc.sketch();
  EXPECT_NE(after, before) << what;
  EXPECT_EQ(doc.undoStack()->count(), steps + 1) << what;
  doc.undoStack()->undo();
  EXPECT_EQ(doc.sketch(), before) << what << ": undo";
  doc.undoStack()->redo();
  EXPECT_EQ(doc.sketch(), after) << what << ": redo";
}

}  // namespace

TEST(SketchCommands, everyActionUndoesAndRedoesExactly) {
  Document doc;
  QSignalSpy changed(&doc, &Document::sketchChanged);
  StrokeOptions o;
  o.weaveDistance = 0.05;
  expectUndoable(doc, [&](const Sketch& s) { return addStroke(s, line({0, 0.5, 0}, {1, 0.5, 0}), o).sketch; }, "draw");
  expectUndoable(doc, [&](const Sketch& s) { return addStroke(s, line({0.5, 0, 0}, {0.5, 1, 0}), o).sketch; }, "weave");
  ASSERT_EQ(doc.sketch().connections.size(), 1u);
  expectUndoable(doc, [](const Sketch& s) { return moveCurve(s, 0, {0, 0.1, 0.05}, AdaptMode::Local); }, "move");
  expectUndoable(doc, [](const Sketch& s) { return copyCurve(s, 1, {0.2, 0, 0}); }, "copy");
  expectUndoable(doc, [](const Sketch& s) { return mirrorCurve(s, 2, parsePlane("x=0"), true, AdaptMode::Local); }, "mirror");
  expectUndoable(doc, [](const Sketch& s) {
    return ironCurve(s, 0, {s.curves[0].parameterEnd() / 2, s.curves[0].parameterEnd() / 2, 0.3}, AdaptMode::Global);
  }, "smooth");
  expectUndoable(doc, [](const Sketch& s) {
    const double end = s.curves[1].parameterEnd();
    return dragCurve(s, 1, {0.1 * end, 0.45 * end, 0.3 * end, s.curves[1].point(0.3 * end) + Eigen::Vector3d(0, 0, 0.1)},
                     AdaptMode::Local);
  }, "drag");
  expectUndoable(doc, [](const Sketch& s) { return deleteCurve(s, 3); }, "delete");
  EXPECT_GT(changed.count(), 0);
}

TEST(SketchCommands, aLiveDragIsOneStepAndAnInvalidSketchChangesNothing) {
  Document doc;
  StrokeOptions o;
  doc.setSketch(addStroke({}, line({0, 0, 0}, {1, 0, 0}), o).sketch, "draw");
  const Sketch start = doc.sketch();
  const int steps = doc.undoStack()->count();
  for (int k = 1; k <= 5; ++k) doc.setSketchLive(moveCurve(start, 0, {0, 0.02 * k, 0}, AdaptMode::Local));
  doc.commitSketchEdit(start, "move");
  EXPECT_EQ(doc.undoStack()->count(), steps + 1);
  const Sketch moved = doc.sketch();
  doc.undoStack()->undo();
  EXPECT_EQ(doc.sketch(), start);
  doc.undoStack()->redo();
  EXPECT_EQ(doc.sketch(), moved);
  Sketch broken = moved;
  broken.connections.push_back({0, 0.0, 0, 0.5});  // curve 0 meeting itself where it is not
  EXPECT_THROW(doc.setSketch(broken, "bad"), InputError);
  EXPECT_THROW(doc.setSketchLive(broken), InputError);
  EXPECT_EQ(doc.sketch(), moved);
  EXPECT_EQ(doc.undoStack()->count(), steps + 1);
}
