#pragma once
// Internal to views/: VTK types appear here, so app/ never includes this header.
#include "core/mesh/control_mesh.h"
#include "views/network_display.h"
#include "views/scored_segment.h"

namespace cw::core { class LimitSurface; }
namespace cw::views { class SolidPreview; struct SketchDisplay; }

#include <vtkActor.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkTubeFilter.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <memory>
#include <string>
#include <vector>

namespace cw::views {

/** The level of the surface's stand-in while things move (see setCoarseSurface): one coarser,
 *  never below level 1. */
inline int coarseLevelFor(int level) { return level > 1 ? level - 1 : level; }

/** What the view draws of a limit surface at a level: VTK data of its tessellations (at the
 *  level, and at the coarse level drawn while things move) and of the control mesh. Made on
 *  any thread, so a worker can prepare it and the GUI thread only swap it in. */
struct SurfaceDrawing {
  const core::LimitSurface* surface = nullptr;
  int level = -1;
  vtkSmartPointer<vtkPolyData> full, coarse, control;  // coarse == full when no coarser level is drawn
};

/** The actors that show a project's surface: the smooth refined surface and, optionally, the
 *  control mesh as a wireframe. Shared by the interactive view and the offscreen renderer so
 *  the CLI's render is exactly what the GUI shows. */
class SurfaceScene {
public:
  SurfaceScene();
  vtkRenderer* renderer() { return renderer_; }
  vtkActor* surfaceActor() { return surface_; }

  /** Replaces the shown surface: its limit tessellation at `level` (2^level segments per
   *  control edge) and the control mesh for the wireframe. Null shows nothing. Nothing is
   *  rebuilt when that surface is shown at that level already; otherwise `prepared` (made by
   *  prepareSurface for this surface and level) saves making the VTK data here. */
  void setSurface(const core::LimitSurface* surface, int level, std::shared_ptr<const SurfaceDrawing> prepared = {});
  static std::shared_ptr<const SurfaceDrawing> prepareSurface(const core::LimitSurface& surface, int level);
  /** Whether setSurface(surface, level) would change nothing. */
  bool shows(const core::LimitSurface* surface, int level) const;
  void setControlMeshVisible(bool visible);
  /** Draws the surface one tessellation level coarser (a quarter of the triangles) while
   *  true: the view's stand-in while things move and full frames are slow. */
  void setCoarseSurface(bool coarse);
  bool coarseSurfaceShown() const;
  bool controlMeshVisible() const;
  bool hasSurface() const { return hasSurface_; }
  /** Frames the surface from a fixed three-quarter direction. */
  void resetCamera();

  /** Replaces the drawn curve network: one tube actor per curve (so a pick names the curve),
   *  spheres at connections, cubes at pins. When the curves are the same ones with the same
   *  point counts, their actors stay and only the tubes of the curves that moved are updated. */
  void setNetwork(const NetworkDisplay& network);
  NetworkUpdate lastNetworkUpdate() const { return lastUpdate_; }
  /** The curve whose actor this is, or -1. */
  int curveOfActor(vtkProp* actor) const;
  const std::vector<vtkSmartPointer<vtkActor>>& curveActors() const { return curveActors_; }

  /** Replaces the drawn scored segments (the analysis heatmap): lines coloured from blue at
   *  `lo` to red at `hi` (scores outside clamp), with a scalar bar. Empty hides both. Leaves
   *  the surface and network as they are. */
  void setVirtualEdges(const std::vector<ScoredSegment>& edges, double lo, double hi);
  bool virtualEdgesVisible() const;
  /** The scalar bar's title: "score", with the highest score when it lies above the range. */
  std::string scalarBarTitle() const;
  /** Colours the surface by a per-control-vertex field, interpolated linearly over each
   *  control triangle (the display of the sizing field: cheap enough to follow a brush), from
   *  `lo` (orange) to `hi` (blue) with a second scalar bar on the left. Empty: plain colour. */
  void setSurfaceField(const std::vector<double>& perControlVertex, double lo, double hi, const std::string& title);
  bool surfaceFieldVisible() const { return !field_.empty() && hasSurface_; }
  /** Replaces the drawn mode shape (the network displaced along a mode): green lines over the
   *  network. Empty hides it. */
  void setModeShape(const std::vector<std::vector<Eigen::Vector3d>>& polylines);
  bool modeShapeVisible() const;
  /** Replaces the drawn slice curves of Slice Analogies (slice_curves_scene.cpp): each slice
   *  before its analogy (thin, white) and after (thick, crimson). Both empty hide them. */
  void setSliceCurves(const std::vector<std::vector<Eigen::Vector3d>>& before,
                      const std::vector<std::vector<Eigen::Vector3d>>& after);
  int sliceCurvesShown() const { return sliceCurves_; }

  /** Replaces the drawn sketch (Sketch mode's space curves and what the mode shows with them;
   *  sketch_scene.cpp). Its actors are made on first use and then only get new data. */
  void setSketch(const SketchDisplay& sketch);
  int sketchCurvesShown() const { return sketchCurves_; }

  /** The printable solid to preview (null: none). Shown instead of the network's tubes while
   *  setSolidShown(true), with red markers at `markers` (places to look at). */
  void setSolid(std::shared_ptr<const SolidPreview> solid);
  void setSolidShown(bool shown);
  bool solidShown() const { return solidShown_ && solidPreview_ != nullptr; }
  void setPrintMarkers(const std::vector<Eigen::Vector3d>& at, double radius);

private:
  void applyNetworkVisibility();
  /** Puts field_ on the shown tessellations' mappers (after a new surface, or a new field). */
  void applySurfaceField();
  bool sameCurveStructure(const NetworkDisplay& network) const;
  void rebuildCurves(const NetworkDisplay& network);
  void updateCurves(const NetworkDisplay& network);

  /** A curve's tube pipeline, kept so that a moved curve only gets new points. */
  struct CurveTube {
    vtkSmartPointer<vtkPoints> points;
    vtkSmartPointer<vtkTubeFilter> tube;
    std::size_t count = 0;
    bool closed = false;
    CurveState state = CurveState::Idle;
  };

  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkActor> surface_;
  vtkNew<vtkActor> wireframe_;
  bool hasSurface_ = false;
  const core::LimitSurface* shownSurface_ = nullptr;
  int shownLevel_ = -1;
  vtkSmartPointer<vtkPolyDataMapper> fullSurface_, coarseSurface_;
  bool coarse_ = false;
  std::vector<vtkSmartPointer<vtkActor>> curveActors_;
  std::vector<CurveTube> curveTubes_;  ///< parallel to curveActors_
  NetworkUpdate lastUpdate_;
  vtkNew<vtkActor> connections_;
  vtkNew<vtkActor> pins_;
  vtkNew<vtkActor> marker_;
  vtkNew<vtkActor> virtualEdges_;
  vtkNew<vtkScalarBarActor> scalarBar_;
  std::string scalarBarTitle_ = "score";
  std::vector<double> field_;
  double fieldLo_ = 0, fieldHi_ = 1;
  vtkNew<vtkScalarBarActor> fieldBar_;
  vtkNew<vtkActor> modeShape_;
  vtkNew<vtkActor> slicesBefore_, slicesAfter_;
  bool sliceActorsAdded_ = false;
  int sliceCurves_ = 0;
  /** A mapper drawing polylines as lines. */
  static vtkSmartPointer<vtkPolyDataMapper> linesMapper(const std::vector<std::vector<Eigen::Vector3d>>& polylines);
  vtkNew<vtkActor> solid_;
  vtkNew<vtkActor> printMarkers_;
  std::shared_ptr<const SolidPreview> solidPreview_;
  bool solidShown_ = false;
  bool glyphsHaveData_[3] = {false, false, false};  ///< connections, pins, marker
  bool printMarkersHaveData_ = false;
  struct SketchActors;
  std::shared_ptr<SketchActors> sketch_;  // shared_ptr: its deleter does not need the type here
  int sketchCurves_ = 0;
};

}  // namespace cw::views
