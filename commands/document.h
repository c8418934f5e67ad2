#pragma once
#include "core/analogy/curve_analogy.h"
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <memory>
#include <vector>

namespace cw::core { class LimitSurface; }

namespace cw::commands {

struct SurfaceState;

/** What becomes of the curve network when a mesh filled from the sketch replaces the surface. */
enum class SketchSurfaceNetwork {
  Clear,               ///< the network starts empty on the new surface, as after an import
  KeepByClosestPoint,  ///< every curve point and pin moves to the nearest point of the new surface
};

/** What a network change touched: a solver step or a drag moves some curves and leaves the
 *  rest of the network as it was (views redraw only those); any other edit changes `whole`. */
struct NetworkChange {
  bool whole = true;
  std::vector<int> moved;  ///< when not whole: the curves whose points or scale changed, ascending
};

/** Owns everything a project holds and the undo stack that changes it. Views read it through
 *  const accessors and narrow signals; every change a user makes goes through a command.
 *  Throwing operations (open, save, import) leave the document unchanged when they fail. */
class Document : public QObject {
  Q_OBJECT
public:
  explicit Document(QObject* parent = nullptr);
  /** Tells no one: the undo stack's clear() on destruction would signal its observers about
   *  a document whose members are already gone (the window read the freed file path). */
  ~Document() override;

  const core::Project& project() const { return project_; }
  const core::ControlMesh& mesh() const { return project_.mesh; }
  const core::CurveLibrary& library() const { return project_.library; }
  const core::Network& network() const { return project_.network; }
  /** The packing's sizing field, one target size per control vertex (empty: none painted). */
  const std::vector<double>& sizing() const { return project_.sizing; }
  /** The sketched space curves and their connection points (Sketch mode). */
  const core::Sketch& sketch() const { return project_.sketch; }
  /** The Loop limit surface of the current mesh, built on first use; null without a mesh.
   *  Shared, so a worker keeps using it safely after the mesh is replaced. */
  std::shared_ptr<const core::LimitSurface> surface() const;
  QUndoStack* undoStack() { return &undo_; }
  QString filePath() const { return filePath_; }
  /** File name for the title bar: the file's name, or "Untitled". */
  QString displayName() const;
  bool isModified() const { return !undo_.isClean() || dirtyWithoutUndo_; }

  // Undoable edits. Each throws core::InputError before changing anything if its input is bad.
  /** Reads a mesh file and replaces the control mesh, as one undo step. Returns the notes
   *  (triangulation, welding) for the status bar. */
  QStringList importMesh(const QString& path);
  /** Imports a mesh after repairing it (core::repairSoup), as one undo step whose name says
   *  what was repaired; returns the notes with the repair's summary first. Throws InputError
   *  when even the repaired mesh is not valid; nothing changes then. */
  QStringList importMeshRepaired(const QString& path);
  /** Imports an already read mesh (core::importMesh's result, e.g. from a worker) with its
   *  limit surface (null: built on first use), as one undo step; `path` names the file,
   *  `repaired` says whether the read repaired it. */
  QStringList importMeshResult(core::MeshImportResult result, const QString& path,
                               std::shared_ptr<const core::LimitSurface> surface, bool repaired,
                               const QString& undoText = {});
  void setParameters(const core::ProjectParameters& parameters);

  // Curve library edits (document_library.cpp). Curve and point indices are checked; a bad one,
  // a non-finite point, an empty or taken name or an out-of-range sample count throws
  // core::InputError and changes nothing.
  /** Inserts a curve (at the end when `index` is -1), its name made unique. Returns its index. */
  int addLibraryCurve(core::LibraryCurve curve, int index = -1);
  /** Adds a built-in curve (core::presetNames()) after the others. Returns its index. */
  int addPresetCurve(const QString& presetName);
  /** Adds a shipped analogy example pair (core::analogyExampleNames()), A then A', after the
   *  others as one undo step. Returns A's index. */
  int addAnalogyExample(const QString& name);
  /** Adds B' of curve `b` by the example pair `a` : `aPrime` (core::analogyOfCurve) after the
   *  others, one undo step. Returns its index. */
  int addAnalogyCurve(int a, int aPrime, int b, const core::AnalogyOptions& options = {});
  /** Inserts a copy named "<name> copy" right after the curve. Returns the copy's index. */
  int duplicateLibraryCurve(int index);
  void renameLibraryCurve(int index, const QString& name);
  void deleteLibraryCurve(int index);
  /** Moves a curve to position `to` of the library's order. */
  void moveLibraryCurve(int from, int to);
  /** Appends a control point after the last one. */
  void addControlPoint(int curve, const Eigen::Vector2d& position);
  /** Inserts a control point so that it gets index `index`. */
  void insertControlPoint(int curve, int index, const Eigen::Vector2d& position);
  /** Moves a control point; calls with the same drag serial (one mouse drag) are one undo step. */
  void moveControlPoint(int curve, int index, const Eigen::Vector2d& position, int dragSerial);
  void deleteControlPoint(int curve, int index);
  void setCurveClosed(int curve, bool closed);
  void setCurveSplineType(int curve, core::SplineType type);
  void setCurveSampleCount(int curve, int count);
  /** Imports every path of an SVG file as curves, as one undo step (a path with malformed data
   *  keeps what comes before the error, named in `warnings`). Returns the new curves' names. */
  QStringList importSvgCurves(const QString& path, QStringList* warnings = nullptr);
  /** Appends the curves of a .cwlib file, as one undo step. Returns their names. */
  QStringList importLibraryFile(const QString& path);
  /** Writes the library as a .cwlib file (atomically); not an edit. */
  void exportLibraryFile(const QString& path) const;
  /** Writes one curve as SVG; not an edit. */
  void exportCurveSvg(int curve, const QString& path) const;

  // Network edits (document_network.cpp). An action on the network (place, drag, connect, ...)
  // changes it live (the solver runs) and then becomes one undo step holding the network
  // before and after.
  /** Live, not undoable: a solver snapshot or a change inside a running action. Validated
   *  (face count must match the surface); emits networkChanged. */
  void setNetworkLive(const core::Network& network);
  /** Ends an action: pushes one undo step from `before` to the current network. No step is
   *  pushed when nothing changed. */
  void commitNetworkEdit(const core::Network& before, const QString& text);
  /** The solver went on relaxing after the last committed action: make that action's "after"
   *  the current network, if it is still the newest step (not undone). Returns whether it did. */
  bool amendLastNetworkEdit();

  // The sizing field (document_sizing.cpp). A brush stroke changes it live, then becomes one
  // undo step holding the field before and after it.
  /** Live, not undoable (a stroke in progress): validated (one positive size per control
   *  vertex, or empty); emits sizingChanged. */
  void setSizingLive(std::vector<double> sizing);
  /** Ends a stroke: one undo step from `before` to the current field (none when unchanged). */
  void commitSizingEdit(const std::vector<double>& before, const QString& text);
  /** An undoable change of the whole field (a fill, a file, clearing it). */
  void setSizing(std::vector<double> sizing, const QString& text);
  // The sketch (document_sketch.cpp). Every sketch action is one undo step holding the sketch
  // before and after; a tool's drag changes it live first. Each validates (core::validateSketch)
  // and throws InputError, changing nothing, for a sketch whose connections do not meet.
  void setSketchLive(core::Sketch sketch);
  /** Ends a live action: one undo step from `before` to the current sketch (none when unchanged). */
  void commitSketchEdit(const core::Sketch& before, const QString& text);
  /** One undoable change of the whole sketch (a stroke, a delete, ...). */
  void setSketch(core::Sketch sketch, const QString& text);
  /** Makes a mesh filled from the sketch (core::fillLoops, already validated) the base surface,
   *  as one undo step like an import. With Clear the curve network starts empty on it; with
   *  KeepByClosestPoint it is moved onto it (core::transferNetwork) and the rod radius stays,
   *  as the curves were laid out for it (without a current mesh there is nothing to keep).
   *  Throws InputError, changing nothing, when the mesh or the transfer fails. */
  void useSketchAsSurface(const core::ControlMesh& mesh, SketchSurfaceNetwork network = SketchSurfaceNetwork::Clear);
  /** Replaces the base surface by a reshaped mesh (Slice Analogies: the refined mesh moved),
   *  as one undo step named `text`: `surface` must be the limit surface of `mesh` (null: built
   *  on first use) and `network` the current network moved onto it (core::transferNetwork,
   *  done with the surface in a worker). The parameters stay; the sizing field goes, as it was
   *  per vertex of the old mesh. Throws InputError, changing nothing, for an invalid mesh or a
   *  network of another surface. */
  void reshapeSurface(const core::ControlMesh& mesh, std::shared_ptr<const core::LimitSurface> surface,
                      core::Network network, const QString& text);
  // How the project was last worked on (core::ProjectSettings): saved with it, not undoable.
  const core::ProjectSettings& settings() const { return project_.settings; }
  /** The analysis parameters last used; a change marks the document modified. Throws
   *  InputError for invalid values (nothing changes). */
  void setAnalysisSettings(const core::AnalysisParameters& analysis);
  /** The camera to restore on open; does not mark the document modified. Throws InputError
   *  for a camera that cannot be rebuilt. */
  void setCameraView(const core::CameraView& camera);
  /** Asks the views to hand in what they keep (aboutToWrite), before a save or an autosave. */
  void prepareToWrite();

  // File operations: not undoable; they reset or mark the undo stack's clean state.
  /** Replaces the document with `start` (by default an empty project), nothing to undo. */
  void newDocument(core::Project start = {});
  void open(const QString& path);
  /** Opens a project read (and its limit surface built) elsewhere, e.g. on a worker so the
   *  window stays responsive: `surface` must be the limit surface of `project.mesh`, or null
   *  (built on first use). `path` is the file it came from. */
  void adoptProject(core::Project project, std::shared_ptr<const core::LimitSurface> surface, const QString& path);
  void save(const QString& path);
  /** Loads a recovery file's content as an unsaved change of `originalPath` (may be empty). */
  void restoreFromRecovery(const QString& recoveryPath, const QString& originalPath);

  // Mutators for commands only (called from redo()/undo()); each emits its narrow signal.
  void replaceSurface(const SurfaceState& state);
  void replaceNetwork(const core::Network& network);
  void replaceSizing(const std::vector<double>& sizing);
  void replaceSketch(const core::Sketch& sketch);
  void replaceParameters(const core::ProjectParameters& parameters);
  void replaceLibraryCurve(int index, const core::LibraryCurve& curve);
  void insertLibraryCurves(int index, const std::vector<core::LibraryCurve>& curves);
  void removeLibraryCurves(int index, int count);
  void moveLibraryCurveTo(int from, int to);

  /** The network parameters for a rod radius: the barrier reach and connection clearance keep
   *  their ratio to the radius. */
  static core::NetworkParameters networkParametersFor(double rodRadius, core::NetworkParameters current);
  /** The rod radius (model units) a newly imported surface of this bounding-box diagonal
   *  starts with: `printedRadiusMm` when the surface is printed `modelSizeMm` across. */
  static double defaultRodRadius(double diagonal, double modelSizeMm, double printedRadiusMm);
  /** The printed rod radius a newly imported surface starts with (Preferences). Throws
   *  InputError unless positive and finite. */
  void setDefaultRodRadiusMm(double millimetres);
  double defaultRodRadiusMm() const { return defaultRodRadiusMm_; }

signals:
  void meshChanged();
  /** The network changed (an edit, undo/redo, or a live solver step). */
  void networkChanged(const cw::commands::NetworkChange& change);
  void parametersChanged();
  /** The sizing field changed (a stroke, undo/redo, a new mesh). */
  void sizingChanged();
  /** The sketch changed (an action, undo/redo). A new or opened project emits documentReset. */
  void sketchChanged();
  /** One library curve's content changed (points, flags, name); the list is the same. */
  void libraryChanged(int curveIndex);
  /** Library curves were added, removed or reordered: views reload the whole library. */
  void libraryReset();
  /** The whole project was replaced (new, open, restore): views rebuild everything. */
  void documentReset();
  void filePathChanged(const QString& path);
  void modifiedChanged(bool modified);
  /** A save or autosave is about to write the project: connect directly to store view state
   *  (setCameraView) first. */
  void aboutToWrite();

private:
  QStringList importMeshWith(const QString& path, const core::MeshImportOptions& options);
  /** The mesh, network and what goes with them as they are now: the "before" of a new surface. */
  SurfaceState currentSurfaceState() const;
  void setFilePath(const QString& path);
  const core::LibraryCurve& checkedCurve(int index) const;
  void resetTo(core::Project project, const QString& path, bool dirty,
               std::shared_ptr<const core::LimitSurface> surface = nullptr);

  core::Project project_;
  mutable std::shared_ptr<const core::LimitSurface> surface_;  ///< cache; reset with the mesh
  QUndoStack undo_;
  QString filePath_;
  double defaultRodRadiusMm_ = core::kDefaultPrintedRodRadiusMm;
  bool dirtyWithoutUndo_ = false;  ///< set by restore-from-recovery: changes that are not on the stack
};

}  // namespace cw::commands
