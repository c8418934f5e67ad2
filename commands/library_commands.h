#pragma once
#include "core/library/library_curve.h"

#include <QUndoCommand>
#include <vector>

namespace cw::commands {

class Document;

/** Any edit of one library curve's content (points, closed, spline type, sample count,
 *  name): keeps the whole curve before and after, so undo restores it exactly. */
class EditLibraryCurveCommand : public QUndoCommand {
public:
  EditLibraryCurveCommand(Document& doc, int index, core::LibraryCurve before, core::LibraryCurve after,
                          const QString& text);
  void redo() override;
  void undo() override;

protected:
  Document& doc_;
  int index_;
  core::LibraryCurve before_, after_;
};

/** Moves one control point. Successive moves of the same point within one drag (same drag
 *  serial) merge, so a whole drag is one undo step however many mouse events it had. */
class MoveControlPointCommand : public EditLibraryCurveCommand {
public:
  enum { Id = 0x4C43 };
  MoveControlPointCommand(Document& doc, int index, int point, int dragSerial, core::LibraryCurve before,
                          core::LibraryCurve after);
  int id() const override { return Id; }
  bool mergeWith(const QUndoCommand* other) override;

private:
  int point_;
  int dragSerial_;
};

/** Inserts curves at a position of the library (add, add preset, duplicate, import). */
class InsertLibraryCurvesCommand : public QUndoCommand {
public:
  InsertLibraryCurvesCommand(Document& doc, int index, std::vector<core::LibraryCurve> curves, const QString& text);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  int index_;
  std::vector<core::LibraryCurve> curves_;
};

/** Removes one curve; undo puts it back at its place. */
class DeleteLibraryCurveCommand : public QUndoCommand {
public:
  DeleteLibraryCurveCommand(Document& doc, int index, core::LibraryCurve curve);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  int index_;
  core::LibraryCurve curve_;
};

/** Moves a curve to another position in the library's order. */
class MoveLibraryCurveCommand : public QUndoCommand {
public:
  MoveLibraryCurveCommand(Document& doc, int from, int to, const QString& name);
  void redo() override;
  void undo() override;

private:
  Document& doc_;
  int from_, to_;
};

}  // namespace cw::commands
