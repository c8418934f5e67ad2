#include "app/gui/main_window.h"

#include "app/gui/edit_relaxation.h"
#include "app/gui/help_dialogs.h"
#include "app/gui/window_layout.h"
#include "views/workstation_style.h"

#include "app/gui/analysis_wiring.h"
#include "app/gui/background_open.h"
#include "app/gui/export_wiring.h"
#include "app/gui/library_wiring.h"

#include "app/gui/network_wiring.h"
#include "app/gui/sketch_wiring.h"
#include "app/gui/surface_display.h"
#include "app/gui/preferences.h"
#include "commands/autosave.h"
#include "commands/live_solver.h"
#include "commands/document.h"
#include "core/mesh/mesh_import.h"
#include "core/mesh/mesh_topology.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"
#include "views/curve_library_dock.h"
#include "views/plot_widget.h"
#include "views/print_panel.h"
#include "views/properties_panel.h"
#include "views/surface_view.h"

#include <QActionGroup>
#include <algorithm>
#include <QApplication>
#include <QCloseEvent>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QCoreApplication>
#include <QDialog>
#include <QMenu>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QUndoView>

namespace cw::app {
namespace {

// No dock narrower than this (pixels): the panels' forms need it to stay readable.
constexpr int kDockMinimumWidth = 220;

/** A dock holding `content`; unless the content scrolls by itself (`scrolls`), it is put in a
 *  scroll area, so a growing panel scrolls instead of growing the window or drawing over its
 *  neighbours. */
QDockWidget* makeDock(QMainWindow* w, const QString& title, const QString& name, QWidget* content,
                      Qt::DockWidgetArea area, bool scrolls = false) {
  auto* dock = new QDockWidget(title, w);
  dock->setObjectName(name);
  dock->setWidget(scrolls ? content : scrollingDockContent(content));
  dock->setMinimumWidth(kDockMinimumWidth);
  w->addDockWidget(area, dock);
  return dock;
}

}  // namespace

MainWindow::MainWindow(const QString& recoveryFolder, QWidget* parent)
    : QMainWindow(parent), document_(std::make_unique<commands::Document>()),
      modes_(plugins::ModeRegistry::withBuiltIns()) {
  views::installWorkstationStyle();
  setObjectName("MainWindow");
  view_ = new views::SurfaceView(this);
  view_->setObjectName("surfaceView");
  setCentralWidget(view_);

  autosave_ = new commands::Autosave(*document_,
                                     recoveryFolder.isEmpty() ? commands::Autosave::defaultFolder() : recoveryFolder,
                                     preferences_.autosaveMinutes * 60 * 1000, this);
  connect(autosave_, &commands::Autosave::autosaveFailed, this,
          [this](const QString& why) { statusBar()->showMessage(tr("Autosave failed: %1").arg(why), 8000); });

  solver_ = new commands::LiveSolver(this);
  relaxation_ = new EditRelaxation(*document_, *solver_, this);
  solverStatus_ = new QLabel(this);
  solverStatus_->setObjectName("solverStatus");
  meshStatus_ = new QLabel(this);
  buildActions();
  buildDocks();
  networkWiring_ = new NetworkWiring(*document_, *solver_, *view_, *energyPlot_, *solverStatus_, this);
  surfaceDisplay_ = new SurfaceDisplay(*document_, *view_, *statusBar(), this);
  sketchWiring_ = new SketchWiring(*document_, *view_, this);
  menuBar()->addMenu(helpMenu_);
  buildModeToolbar();
  wireDocument();
  statusBar()->addPermanentWidget(solverStatus_);
  statusBar()->addPermanentWidget(meshStatus_);
  applyPreferences(loadPreferences());
  refreshMesh();
  refreshTitle();
  resize(1400, 900);
  applyDefaultDockSizes(*this);
  defaultLayout_ = saveState();
  view_->setFocus();  // the keyboard starts with the 3D view, not a dock's text field
  statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() {
  if (modes_.active()) modes_.active()->deactivate();
  solver_->stop();
}

void MainWindow::resetLayout() {
  restoreState(defaultLayout_);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->show();
  applyDefaultDockSizes(*this);
}

bool MainWindow::restoreSession() { return restoreWindowSession(*this); }

void MainWindow::settleMode() {
  relaxation_->settle();
  if (modes_.active()) modes_.active()->settle();
}

bool MainWindow::addConnections(const std::vector<core::Connection>& connections, const QString& text,
                                QString* error) {
  settleMode();  // the running solver's result first, so the edit starts from it
  const core::Network before = document_->network();
  core::Network after = before;
  std::vector<int> curves;
  try {
    for (const core::Connection& c : connections) {
      after.addConnection(c);
      curves.insert(curves.end(), {c.curveA, c.curveB});
    }
    document_->setNetworkLive(after);
  } catch (const core::InputError& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  document_->commitNetworkEdit(before, text);
  std::sort(curves.begin(), curves.end());
  curves.erase(std::unique(curves.begin(), curves.end()), curves.end());
  // The designer stays in the mode (and the docks) they were in: the relaxation runs anyway.
  if (modes_.active() && modes_.active()->relax(curves)) return true;
  QString why;
  if (!relaxation_->start(curves, &why) && !why.isEmpty())
    statusBar()->showMessage(tr("The solver cannot relax this edit: %1").arg(why), 8000);
  return true;
}

bool MainWindow::activateMode(const QString& id) {
  settleMode();
  if (!modes_.activate(id, modeContext_)) return false;
  for (QAction* a : modeActions_->actions())
    if (a->data().toString() == id) a->setChecked(true);
  QWidget* panel = modes_.active()->panel();
  if (modeScroll_->widget() != panel || !panel) {
    QWidget* old = modeScroll_->takeWidget();
    if (old && old->property("modePlaceholder").toBool()) delete old;
    else if (old) old->setParent(nullptr);  // the mode owns its panel
    if (!panel) {
      panel = new QLabel(tr("This mode has no settings."));
      panel->setProperty("modePlaceholder", true);
    }
    modeScroll_->setWidget(panel);
  }
  modeDock_->setWindowTitle(modes_.active()->name());
  return true;
}

void MainWindow::buildActions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&New"), QKeySequence::New, this, &MainWindow::onNew);
  file->addAction(tr("&Open..."), QKeySequence::Open, this, &MainWindow::onOpen);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  file->addAction(tr("&Save"), QKeySequence::Save, this, &MainWindow::onSave);
  file->addAction(tr("Save &As..."), QKeySequence::SaveAs, this, &MainWindow::onSaveAs);
  file->addSeparator();
  file->addAction(tr("&Import Mesh..."), QKeySequence(tr("Ctrl+I")), this, &MainWindow::onImportMesh);
  QAction* exportSolid = file->addAction(tr("&Export for Printing..."), QKeySequence(tr("Ctrl+E")), this, [this] {
    settleMode();  // the solver's last step is what gets printed
    exportWiring_->openDialog();
  });
  exportSolid->setObjectName("exportForPrinting");
  file->addSeparator();
  file->addAction(tr("&Preferences..."), QKeySequence::Preferences, this, &MainWindow::onPreferences)
      ->setObjectName("actionPreferences");
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
  refreshRecentMenu();

  buildEditActions(menuBar()->addMenu(tr("&Edit")));

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  showControlMesh_ = viewMenu_->addAction(tr("Show &Control Mesh"));
  showControlMesh_->setCheckable(true);
  showControlMesh_->setShortcut(QKeySequence(tr("Ctrl+W")));
  connect(showControlMesh_, &QAction::toggled, view_, &views::SurfaceView::setControlMeshVisible);
  viewMenu_->addAction(tr("&Reset Camera"), QKeySequence(tr("Ctrl+R")), view_, &views::SurfaceView::resetCamera);
  viewMenu_->addAction(tr("Save &Screenshot..."), QKeySequence(tr("Ctrl+Shift+P")), this, &MainWindow::onScreenshot);
  viewMenu_->addAction(tr("Reset &Layout"), this, &MainWindow::resetLayout)->setObjectName("resetLayout");
  viewMenu_->addSeparator();
  // Added to the menu bar after the View menu fills (buildDocks), so Help stays last.
  helpMenu_ = new QMenu(tr("&Help"), this);
  helpMenu_->addAction(tr("&Quick Start"), QKeySequence::HelpContents, this, [this] {
    if (!quickStart_) quickStart_ = makeQuickStartDialog(this);
    quickStart_->show();
    quickStart_->raise();
  })->setObjectName("quickStart");
  helpMenu_->addAction(tr("&About Curvework"), this,
                       [this] { showAboutDialog(this, QCoreApplication::applicationVersion()); });
}

void MainWindow::buildEditActions(QMenu* edit) {
  // Our own actions rather than QUndoStack's: the running solver must settle into the last
  // step before that step is undone.
  QUndoStack* stack = document_->undoStack();
  QAction* undo = edit->addAction(tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = edit->addAction(tr("&Redo"));
  redo->setShortcuts({QKeySequence::Redo, QKeySequence(tr("Ctrl+Y"))});
  connect(undo, &QAction::triggered, this, [this, stack] { settleMode(); stack->undo(); });
  connect(redo, &QAction::triggered, this, [this, stack] { settleMode(); stack->redo(); });
  auto refresh = [this, undo, redo, stack] {
    undo->setEnabled(stack->canUndo());
    redo->setEnabled(stack->canRedo());
    undo->setText(stack->canUndo() ? tr("&Undo %1").arg(stack->undoText()) : tr("&Undo"));
    redo->setText(stack->canRedo() ? tr("&Redo %1").arg(stack->redoText()) : tr("&Redo"));
  };
  connect(stack, &QUndoStack::indexChanged, this, refresh);
  connect(stack, &QUndoStack::cleanChanged, this, refresh);
  refresh();
}

void MainWindow::buildDocks() {
  properties_ = new views::PropertiesPanel(this);
  connect(properties_, &views::PropertiesPanel::parametersEdited, this, [this](const core::ProjectParameters& p) {
    try {
      document_->setParameters(p);
    } catch (const core::InputError& e) {
      properties_->setParameters(document_->project().parameters);
      showError(tr("Parameters"), QString::fromUtf8(e.what()));
    }
  });
  undoView_ = new QUndoView(document_->undoStack(), this);
  undoView_->setEmptyLabel(tr("<opened>"));
  auto* libraryDock = new views::CurveLibraryDock(this);
  connectLibraryDock(
      libraryDock, document_.get(), [this](const QString& title, const QString& message) { showError(title, message); },
      [this](const QString& message) { statusBar()->showMessage(message, 8000); });
  QDockWidget* library =
      makeDock(this, tr("Curve Library"), "curveLibraryDock", libraryDock, Qt::LeftDockWidgetArea, true);
  QDockWidget* props = makeDock(this, tr("Properties"), "propertiesDock", properties_, Qt::RightDockWidgetArea);
  auto* analysisPanel = new views::AnalysisPanel(this);
  analysisPanel->setObjectName("analysisPanel");
  analysisWiring_ = new AnalysisWiring(*document_, *analysisPanel, *view_, this);
  connect(analysisWiring_, &AnalysisWiring::connectionsRequested, this,
          [this](const std::vector<core::Connection>& connections, const QString& text) {
            QString error;
            if (!addConnections(connections, text, &error)) showError(text, error);
          });
  QDockWidget* analysis = makeDock(this, tr("Analysis"), "analysisDock", analysisPanel, Qt::RightDockWidgetArea, true);
  auto* printPanel = new views::PrintPanel(this);
  exportWiring_ = new ExportWiring(*document_, *printPanel, *view_, this, this);
  connect(exportWiring_, &ExportWiring::exportEnded, this,
          [this](bool, const QString& message) { statusBar()->showMessage(message, 10000); });
  QDockWidget* print = makeDock(this, tr("Print"), "printDock", printPanel, Qt::RightDockWidgetArea, true);
  connect(exportWiring_, &ExportWiring::exportStarted, print, &QDockWidget::raise);
  tabifyDockWidget(analysis, print);
  analysis->raise();
  QDockWidget* history = makeDock(this, tr("Undo History"), "undoHistoryDock", undoView_, Qt::LeftDockWidgetArea, true);
  energyPlot_ = new views::PlotWidget(this);
  energyPlot_->setObjectName("energyPlot");
  QDockWidget* energy = makeDock(this, tr("Solver Energy"), "energyDock", energyPlot_, Qt::RightDockWidgetArea, true);
  modeScroll_ = scrollingDockContent(nullptr);
  modeDock_ = makeDock(this, tr("Mode"), "modeDock", modeScroll_, Qt::RightDockWidgetArea, true);
  tabifyDockWidget(props, modeDock_);
  for (QDockWidget* d : {library, history, props, modeDock_, energy, analysis, print})
    viewMenu_->addAction(d->toggleViewAction());
}

void MainWindow::buildModeToolbar() {
  QToolBar* bar = addToolBar(tr("Modes"));
  bar->setObjectName("modeToolbar");
  modeActions_ = new QActionGroup(this);
  modeActions_->setExclusive(true);
  modeContext_.document = document_.get();
  modeContext_.showStatus = [this](const QString& s) { statusBar()->showMessage(s, 10000); };
  modeContext_.requestRedraw = [this] { view_->requestFrame(); };
  modeContext_.solver = solver_;
  modeContext_.setHighlight = [this](const plugins::NetworkHighlight& h) { networkWiring_->setHighlight(h); };
  modeContext_.showSizing = [this](bool on) { surfaceDisplay_->setSizingShown(on); };
  modeContext_.setSketchHighlight = [this](const plugins::SketchHighlight& h) { sketchWiring_->setHighlight(h); };
  modeContext_.setSliceCurves = [this](const auto& before, const auto& after) { view_->setSliceCurves(before, after); };
  modeContext_.showRegion = [this](const std::vector<char>& region) { surfaceDisplay_->setRegion(region); };
  modeContext_.toScreen = [this](const Eigen::Vector3d& p) { return view_->projectPoint(p); };
  modeContext_.pixelSize = [this](const Eigen::Vector3d& p) { return view_->pixelSize(p); };
  for (const auto& mode : modes_.modes()) {
    QAction* a = bar->addAction(QIcon::fromTheme(mode->iconName()), mode->name());
    a->setToolTip(mode->toolTip());
    a->setCheckable(true);
    a->setData(mode->id());
    modeActions_->addAction(a);
    connect(a, &QAction::triggered, this, [this, id = mode->id()] { activateMode(id); });
  }
  if (!modes_.modes().empty()) activateMode(modes_.modes().front()->id());
  view_->setKeyHandler([this](int key, Qt::KeyboardModifiers mods) {
    return modes_.active() && modes_.active()->key(key, mods);
  });
  view_->setPointerHandler([this](const views::PointerEvent& e) {
    plugins::LayoutMode* mode = modes_.active();
    if (!mode) return false;
    plugins::ViewEvent ev;
    ev.hit = e.hit;
    if (e.hit && e.kind != views::PointerEvent::Kind::Move)
      if (auto surface = document_->surface()) ev.surfacePoint = surface->closestPoint(e.position).point;
    ev.position = e.position;
    ev.button = e.button;
    ev.buttons = e.buttons;
    ev.modifiers = e.modifiers;
    ev.screenPos = e.widgetPos;
    ev.viewDirection = e.viewDirection;
    ev.rayOrigin = e.rayOrigin;
    ev.rayDirection = e.rayDirection;
    ev.curve = e.curve;
    ev.curvePosition = e.curvePosition;
    try {  // a mode's failure is reported, never the end of the session
      switch (e.kind) {
        case views::PointerEvent::Kind::Press: return mode->press(ev);
        case views::PointerEvent::Kind::Move: return e.buttons != Qt::NoButton && mode->drag(ev);
        case views::PointerEvent::Kind::Release: return mode->release(ev);
      }
    } catch (const std::exception& err) {
      statusBar()->showMessage(tr("%1: %2").arg(mode->name(), QString::fromUtf8(err.what())), 10000);
      return true;
    }
    return false;
  });
}

void MainWindow::wireDocument() {
  connect(document_.get(), &commands::Document::meshChanged, this, &MainWindow::refreshMesh);
  connect(document_.get(), &commands::Document::documentReset, this, [this] {
    refreshMesh();
    properties_->setParameters(document_->project().parameters);
  });
  connect(document_.get(), &commands::Document::parametersChanged, this, [this] {
    properties_->setParameters(document_->project().parameters);
    refreshMesh();
  });
  // Direct: the camera must be in the project before the save or autosave writes it.
  connect(document_.get(), &commands::Document::aboutToWrite, this, [this] {
    if (!document_->mesh().empty()) document_->setCameraView(view_->cameraView());
  });
  connect(document_.get(), &commands::Document::modifiedChanged, this, &MainWindow::refreshTitle);
  connect(document_.get(), &commands::Document::filePathChanged, this, &MainWindow::refreshTitle);
  connect(document_->undoStack(), &QUndoStack::indexChanged, this, &MainWindow::refreshTitle);
}

void MainWindow::refreshMesh() {
  const core::ControlMesh& mesh = document_->mesh();
  surfaceDisplay_->refresh();
  if (mesh.empty()) {
    meshStatus_->setText(tr("No mesh: File > Import Mesh (Ctrl+I)"));
    properties_->setMeshSummary(tr("No mesh loaded. Use File > Import Mesh."));
    return;
  }
  const core::MeshTopology t = core::analyzeTopology(mesh);
  QString summary = tr("%1\n%2 vertices, %3 faces\n%4 edges, ")
                        .arg(QString::fromStdString(document_->project().meshSource))
                        .arg(t.vertexCount).arg(t.faceCount).arg(t.edgeCount);
  summary += t.closed ? tr("closed, genus %1").arg(t.genus.value_or(0))
                      : tr("open, %1 boundary loop(s)").arg(t.boundaryLoops);
  if (t.components > 1) summary += tr(", %1 components").arg(t.components);
  properties_->setMeshSummary(summary);
  meshStatus_->setText(tr("%1 vertices  %2 faces").arg(t.vertexCount).arg(t.faceCount));
}

void MainWindow::refreshTitle() {
  setWindowTitle(QStringLiteral("%1[*] - Curvework").arg(document_->displayName()));
  setWindowModified(document_->isModified());
}

void MainWindow::showError(const QString& title, const QString& message) {
  statusBar()->showMessage(message, 10000);
  QMessageBox::warning(this, title, message);
}

void MainWindow::showProjectCamera() {
  // The camera the project was saved with; otherwise the new surface, whole (the last camera
  // belonged to another shape).
  if (const auto& c = document_->settings().camera)
    view_->setCameraView(*c);
  else
    view_->resetCamera();
}

bool MainWindow::openPath(const QString& path, QString* error) {
  try {
    if (QFileInfo(path).suffix().compare("cwk", Qt::CaseInsensitive) == 0) {
      // The surface is built on a worker: the window keeps drawing meanwhile.
      std::optional<OpenedProject> opened = openInBackground(this, path, error);
      if (!opened) return false;
      document_->adoptProject(std::move(opened->project), std::move(opened->surface), path);
      showProjectCamera();
      rememberRecent(document_->filePath());
      statusBar()->showMessage(tr("Opened %1").arg(document_->displayName()), 5000);
      return true;
    }
  } catch (const std::exception& e) {  // InputError, or anything else a reader let through
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  // A mesh file is imported into the current project, as an undoable step.
  if (!importMeshPath(path, error)) return false;
  rememberRecent(QFileInfo(path).absoluteFilePath());
  return true;
}

bool MainWindow::importMeshPath(const QString& path, QString* error) {
  try {
    // The window keeps drawing meanwhile.
    std::optional<ImportedMesh> imported =
        importInBackground(this, path, {}, document_->project().parameters.displaySubdivisionLevel, error);
    if (!imported) return false;
    const QStringList notes =
        document_->importMeshResult(std::move(imported->result), path, std::move(imported->surface), false);
    QString msg = tr("Imported %1").arg(QFileInfo(path).fileName());
    if (!notes.isEmpty()) msg += QStringLiteral(": ") + notes.join(QStringLiteral("; "));
    statusBar()->showMessage(msg, 10000);
    view_->resetCamera();
    return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
}

bool MainWindow::savePath(const QString& path, QString* error) {
  settleMode();  // save the settled network, not a snapshot of a running solve
  try {
    document_->save(path);
    autosave_->discard();  // the saved file now holds everything the recovery file did
    rememberRecent(document_->filePath());
    statusBar()->showMessage(tr("Saved %1").arg(document_->displayName()), 5000);
    return true;
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
}

bool MainWindow::saveScreenshot(const QString& path, QString* error) {
  const QImage image = view_->grabView();
  if (image.isNull() || !image.save(path, "PNG")) {
    if (error) *error = tr("cannot write screenshot %1").arg(path);
    return false;
  }
  statusBar()->showMessage(tr("Screenshot saved to %1").arg(path), 5000);
  return true;
}

void MainWindow::offerRecovery() {
  if (!autosave_->recoveryAvailable()) return;
  const QString original = autosave_->recoveredOriginalPath();
  const QString when = QFileInfo(autosave_->recoveryFile()).lastModified().toString(Qt::TextDate);
  QMessageBox box(QMessageBox::Question, tr("Restore unsaved work?"),
                  tr("Curvework did not close cleanly last time. Unsaved work of %1 was kept at %2.\n"
                     "Restore it?")
                      .arg(original.isEmpty() ? tr("an untitled project") : QFileInfo(original).fileName(), when),
                  QMessageBox::NoButton, this);
  box.setObjectName("recoveryQuestion");
  QPushButton* restore = box.addButton(tr("Restore"), QMessageBox::AcceptRole);
  box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
  box.setDefaultButton(restore);
  box.exec();
  if (box.clickedButton() == static_cast<QAbstractButton*>(restore)) {
    try {
      document_->restoreFromRecovery(autosave_->recoveryFile(), original);
      showProjectCamera();
      statusBar()->showMessage(tr("Restored unsaved work"), 8000);
      return;  // keep the recovery file until the user saves or exits cleanly
    } catch (const core::InputError& e) {
      showError(tr("Restore failed"), QString::fromUtf8(e.what()));
    }
  }
  autosave_->discard();
}

bool MainWindow::maybeSave() {
  if (!document_->isModified()) return true;
  const auto answer = QMessageBox::warning(
      this, tr("Unsaved changes"), tr("%1 has unsaved changes. Save them?").arg(document_->displayName()),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return onSave();
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  settleMode();
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  autosave_->discard();  // a clean exit: nothing to recover next time
  saveWindowSession(*this);
  event->accept();
}

}  // namespace cw::app
