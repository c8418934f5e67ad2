#pragma once
#include <QObject>
#include <QString>
#include <vector>

namespace cw::commands { class Document; class LiveSolver; }

namespace cw::app {

/** Lets the network relax after an edit made outside Manual Layout (Connect Weak Spot, Convert
 *  Contacts in the Analysis dock), without switching modes: the live solver moves the edited
 *  curves, each step folded into the document's last undo step, until the network settles.
 *  Undo or redo stops it (the solve is about a network that no longer is the document's). */
class EditRelaxation : public QObject {
  Q_OBJECT
public:
  EditRelaxation(commands::Document& doc, commands::LiveSolver& solver, QObject* parent = nullptr);

  /** Starts relaxing `curves` (the others hold still). False and `error` set when the solver
   *  refuses the start; nothing then runs and the document is as it was. */
  bool start(const std::vector<int>& curves, QString* error);
  /** Stops, keeping the last step in the last undo step. Safe to call when idle. */
  void settle();
  bool running() const { return running_; }

private:
  void onStepped();
  void fold();

  commands::Document& doc_;
  commands::LiveSolver& solver_;
  bool running_ = false;
  bool folding_ = false;  ///< our own amend of the last step, not an undo
};

}  // namespace cw::app
