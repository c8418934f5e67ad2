#include "commands/library_commands.h"

#include "commands/document.h"

namespace cw::commands {

EditLibraryCurveCommand::EditLibraryCurveCommand(Document& doc, int index, core::LibraryCurve before,
                                                 core::LibraryCurve after, const QString& text)
    : QUndoCommand(text), doc_(doc), index_(index), before_(std::move(before)), after_(std::move(after)) {}

void EditLibraryCurveCommand::redo() { doc_.replaceLibraryCurve(index_, after_); }
void EditLibraryCurveCommand::undo() { doc_.replaceLibraryCurve(index_, before_); }

MoveControlPointCommand::MoveControlPointCommand(Document& doc, int index, int point, int dragSerial,
                                                 core::LibraryCurve before, core::LibraryCurve after)
    : EditLibraryCurveCommand(doc, index, before, std::move(after),
                              QObject::tr("Move Point of %1").arg(QString::fromStdString(before.name))),
      point_(point), dragSerial_(dragSerial) {}

bool MoveControlPointCommand::mergeWith(const QUndoCommand* other) {
  const auto* m = static_cast<const MoveControlPointCommand*>(other);
  if (m->index_ != index_ || m->point_ != point_ || m->dragSerial_ != dragSerial_) return false;
  after_ = m->after_;  // keep the first "before" and the newest "after"
  return true;
}

InsertLibraryCurvesCommand::InsertLibraryCurvesCommand(Document& doc, int index, std::vector<core::LibraryCurve> curves,
                                                       const QString& text)
    : QUndoCommand(text), doc_(doc), index_(index), curves_(std::move(curves)) {}

void InsertLibraryCurvesCommand::redo() { doc_.insertLibraryCurves(index_, curves_); }
void InsertLibraryCurvesCommand::undo() { doc_.removeLibraryCurves(index_, static_cast<int>(curves_.size())); }

DeleteLibraryCurveCommand::DeleteLibraryCurveCommand(Document& doc, int index, core::LibraryCurve curve)
    : QUndoCommand(QObject::tr("Delete Curve %1").arg(QString::fromStdString(curve.name))), doc_(doc), index_(index),
      curve_(std::move(curve)) {}

void DeleteLibraryCurveCommand::redo() { doc_.removeLibraryCurves(index_, 1); }
void DeleteLibraryCurveCommand::undo() { doc_.insertLibraryCurves(index_, {curve_}); }

MoveLibraryCurveCommand::MoveLibraryCurveCommand(Document& doc, int from, int to, const QString& name)
    : QUndoCommand(QObject::tr("Reorder Curve %1").arg(name)), doc_(doc), from_(from), to_(to) {}

void MoveLibraryCurveCommand::redo() { doc_.moveLibraryCurveTo(from_, to_); }
void MoveLibraryCurveCommand::undo() { doc_.moveLibraryCurveTo(to_, from_); }

}  // namespace cw::commands
