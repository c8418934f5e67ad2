#pragma once
#include "plugins/mode_registry.h"
#include "views/preferences_dialog.h"

#include <QMainWindow>
#include <memory>
#include <vector>

class QAction;
class QDialog;
class QDockWidget;
class QActionGroup;
class QLabel;
class QMenu;
class QScrollArea;
class QUndoView;

namespace cw::commands { class Autosave; class Document; class LiveSolver; }
namespace cw::core { struct Connection; }
namespace cw::views { class PlotWidget; class PropertiesPanel; class SurfaceView; }

namespace cw::app {

class AnalysisWiring;
class EditRelaxation;
class ExportWiring;
class NetworkWiring;
class SurfaceDisplay;

/** The workstation window: wiring only. Document signals go to views, view events go to the
 *  active layout mode, menu actions go to the document (and so through the undo stack). */
class MainWindow : public QMainWindow {
  Q_OBJECT
public:
  /** `recoveryFolder` empty: the default app-data location. */
  explicit MainWindow(const QString& recoveryFolder = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  commands::Document& document() { return *document_; }
  views::SurfaceView& view() { return *view_; }
  commands::Autosave& autosave() { return *autosave_; }
  plugins::ModeRegistry& modes() { return modes_; }
  commands::LiveSolver& solver() { return *solver_; }
  ExportWiring& exportWiring() { return *exportWiring_; }
  NetworkWiring& networkWiring() { return *networkWiring_; }
  SurfaceDisplay& surfaceDisplay() { return *surfaceDisplay_; }
  /** Activates a layout mode by id, as its toolbar button does. */
  bool activateMode(const QString& id);
  /** Lets the active mode finish background work before the document is undone or saved. */
  void settleMode();
  /** Adds connections to the network as one undo step named `text`, then lets the solver join
   *  them (in the active mode, which stays active). False and `error` set
   *  when they are not valid for the network (nothing changes). */
  bool addConnections(const std::vector<core::Connection>& connections, const QString& text, QString* error);

  /** Opens a project (.cwk) or imports a mesh file, reading it and building its surface on a
   *  worker. Returns false and sets `error` (the document unchanged) on failure, or leaves it
   *  empty when the designer cancelled; the interactive paths show the error in a dialog. */
  bool openPath(const QString& path, QString* error);
  /** The camera the project was saved with, or the whole surface. */
  void showProjectCamera();
  bool importMeshPath(const QString& path, QString* error);
  /** Imports a mesh; if it is refused for defects a repair can fix, asks (listing what will
   *  change) and imports it repaired. The interactive path of File > Import Mesh and Open. */
  bool importMeshInteractively(const QString& path);
  bool savePath(const QString& path, QString* error);
  bool saveScreenshot(const QString& path, QString* error);

  /** File > New, and the first start: a project with the built-in curves in its library. */
  void startNewProject();
  /** View > Reset Layout: every dock back where it starts, at its default size. */
  void resetLayout();
  /** The window geometry and dock layout of the last session, if there is one (true). */
  bool restoreSession();

  /** File > Preferences' values, applied at once: the unit lengths are shown in, a new
   *  surface's rod radius, the material a first analysis assumes, the autosave interval. */
  void applyPreferences(const views::Preferences& p);
  const views::Preferences& preferences() const { return preferences_; }

  /** After a crash: asks whether to restore the recovery file, and does. */
  void offerRecovery();
  /** Asks to save unsaved changes; false when the user cancels. */
  bool maybeSave();

protected:
  void closeEvent(QCloseEvent* event) override;

private:
  void buildActions();
  void buildDocks();
  void buildModeToolbar();
  void buildEditActions(QMenu* edit);
  void wireDocument();
  void refreshMesh();
  void refreshTitle();
  void refreshRecentMenu();
  void rememberRecent(const QString& path);
  void showError(const QString& title, const QString& message);

  void onNew();
  void onOpen();
  bool onSave();
  bool onSaveAs();
  void onImportMesh();
  void onScreenshot();
  void onPreferences();

  std::unique_ptr<commands::Document> document_;
  commands::Autosave* autosave_ = nullptr;
  views::SurfaceView* view_ = nullptr;
  views::PropertiesPanel* properties_ = nullptr;
  QUndoView* undoView_ = nullptr;
  QLabel* meshStatus_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QMenu* helpMenu_ = nullptr;
  QDialog* quickStart_ = nullptr;
  QAction* showControlMesh_ = nullptr;
  QActionGroup* modeActions_ = nullptr;
  commands::LiveSolver* solver_ = nullptr;
  NetworkWiring* networkWiring_ = nullptr;
  SurfaceDisplay* surfaceDisplay_ = nullptr;
  class SketchWiring* sketchWiring_ = nullptr;
  EditRelaxation* relaxation_ = nullptr;  ///< relaxes edits made outside Manual Layout
  ExportWiring* exportWiring_ = nullptr;
  AnalysisWiring* analysisWiring_ = nullptr;
  views::Preferences preferences_;
  QDockWidget* modeDock_ = nullptr;
  QScrollArea* modeScroll_ = nullptr;  ///< the mode dock's content: holds the active mode's panel
  QByteArray defaultLayout_;           ///< the dock layout as built, for Reset Layout
  views::PlotWidget* energyPlot_ = nullptr;
  QLabel* solverStatus_ = nullptr;
  plugins::ModeRegistry modes_;
  plugins::ModeContext modeContext_;
};

}  // namespace cw::app
