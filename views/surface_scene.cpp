#include "views/surface_scene.h"

#include "core/surface/limit_surface.h"
#include "views/solid_preview_data.h"

#include <algorithm>
#include <cstdio>

#include <vtkAppendPolyData.h>
#include <vtkCamera.h>
#include <vtkCubeSource.h>
#include <vtkGlyph3D.h>
#include <vtkPolyLine.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkLookupTable.h>
#include <vtkTextProperty.h>

namespace cw::views {
namespace {

vtkSmartPointer<vtkPolyData> toPolyData(const core::ControlMesh& m) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(m.vertexCount());
  for (int i = 0; i < m.vertexCount(); ++i) points->SetPoint(i, m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  for (int f = 0; f < m.faceCount(); ++f) {
    const vtkIdType ids[3] = {m.faces(f, 0), m.faces(f, 1), m.faces(f, 2)};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(cells);
  return poly;
}

constexpr int kScalarBarTitlePoints = 15;
constexpr double kPreviewOpacity = 0.65;  // a curve about to be placed shows the surface through it
/** Sides of a curve's tube, still and while things move (with the coarse surface). The tubes
 *  are most of the scene's triangles (40 curves of the bunny: about 80,000 against the coarse
 *  surface's 15,000), and a software renderer shades vertices on the GUI thread. */
constexpr int kTubeSides = 10;
constexpr int kInteractiveTubeSides = 5;
constexpr int kScalarBarLabelPoints = 13;

std::string formatScore(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

}  // namespace

SurfaceScene::SurfaceScene() {
  // A soft vertical gradient reads as "workspace" and keeps silhouettes visible.
  renderer_->GradientBackgroundOn();
  renderer_->SetBackground(0.20, 0.22, 0.25);
  renderer_->SetBackground2(0.42, 0.45, 0.50);
  surface_->GetProperty()->SetColor(0.86, 0.80, 0.70);
  surface_->GetProperty()->SetSpecular(0.25);
  surface_->GetProperty()->SetSpecularPower(30);
  wireframe_->GetProperty()->SetRepresentationToWireframe();
  wireframe_->GetProperty()->SetColor(0.15, 0.25, 0.45);
  wireframe_->GetProperty()->SetLineWidth(1.0);
  wireframe_->GetProperty()->LightingOff();
  wireframe_->VisibilityOff();
  wireframe_->PickableOff();
  renderer_->AddActor(surface_);
  renderer_->AddActor(wireframe_);
  connections_->GetProperty()->SetColor(0.95, 0.85, 0.20);
  pins_->GetProperty()->SetColor(0.85, 0.20, 0.85);
  marker_->GetProperty()->SetColor(0.20, 0.90, 0.40);
  for (vtkActor* a : {connections_.Get(), pins_.Get(), marker_.Get()}) {
    a->PickableOff();
    a->VisibilityOff();
    renderer_->AddActor(a);
  }
  virtualEdges_->PickableOff();
  virtualEdges_->VisibilityOff();
  virtualEdges_->GetProperty()->SetLineWidth(3.0);
  virtualEdges_->GetProperty()->LightingOff();  // the colour is the datum: no shading
  renderer_->AddActor(virtualEdges_);
  scalarBar_->SetTitle("score");
  scalarBar_->SetNumberOfLabels(5);
  scalarBar_->SetMaximumWidthInPixels(90);
  scalarBar_->SetPosition(0.86, 0.1);
  scalarBar_->SetWidth(0.1);
  scalarBar_->SetHeight(0.8);
  // Fixed text sizes: fitted ones shrink the title when it gains its second line ("max ...").
  scalarBar_->UnconstrainedFontSizeOn();
  scalarBar_->GetTitleTextProperty()->SetFontSize(kScalarBarTitlePoints);
  scalarBar_->GetLabelTextProperty()->SetFontSize(kScalarBarLabelPoints);
  scalarBar_->GetAnnotationTextProperty()->SetFontSize(kScalarBarLabelPoints);
  scalarBar_->VisibilityOff();
  renderer_->AddActor2D(scalarBar_);
  fieldBar_->SetNumberOfLabels(5);
  fieldBar_->SetMaximumWidthInPixels(90);
  fieldBar_->SetPosition(0.02, 0.1);
  fieldBar_->SetWidth(0.1);
  fieldBar_->SetHeight(0.8);
  fieldBar_->UnconstrainedFontSizeOn();
  fieldBar_->GetTitleTextProperty()->SetFontSize(kScalarBarTitlePoints);
  fieldBar_->GetLabelTextProperty()->SetFontSize(kScalarBarLabelPoints);
  fieldBar_->VisibilityOff();
  renderer_->AddActor2D(fieldBar_);
  modeShape_->PickableOff();
  modeShape_->VisibilityOff();
  modeShape_->GetProperty()->SetColor(0.10, 0.85, 0.35);
  modeShape_->GetProperty()->SetLineWidth(4.0);
  modeShape_->GetProperty()->LightingOff();
  renderer_->AddActor(modeShape_);
  // The solid in the colour of sintered PA12.
  solid_->GetProperty()->SetColor(0.93, 0.92, 0.88);
  solid_->GetProperty()->SetSpecular(0.3);
  solid_->GetProperty()->SetSpecularPower(20);
  solid_->PickableOff();
  solid_->VisibilityOff();
  renderer_->AddActor(solid_);
  printMarkers_->GetProperty()->SetColor(0.95, 0.15, 0.10);
  printMarkers_->GetProperty()->SetOpacity(0.6);
  printMarkers_->PickableOff();
  printMarkers_->VisibilityOff();
  renderer_->AddActor(printMarkers_);
}

namespace {

vtkSmartPointer<vtkPolyData> glyphs(const std::vector<Eigen::Vector3d>& at, vtkPolyDataAlgorithm* shape) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  for (const auto& p : at) pts->InsertNextPoint(p.x(), p.y(), p.z());
  auto centres = vtkSmartPointer<vtkPolyData>::New();
  centres->SetPoints(pts);
  vtkNew<vtkGlyph3D> g;
  g->SetInputData(centres);
  g->SetSourceConnection(shape->GetOutputPort());
  g->ScalingOff();
  g->Update();
  return g->GetOutput();
}

void showGlyphs(vtkActor* actor, const std::vector<Eigen::Vector3d>& at, vtkPolyDataAlgorithm* shape) {
  actor->SetVisibility(!at.empty());
  if (at.empty()) return;
  vtkNew<vtkPolyDataMapper> m;
  m->SetInputData(glyphs(at, shape));
  actor->SetMapper(m);
}

}  // namespace

namespace {

void styleCurve(vtkActor* actor, CurveState state) {
  const std::array<double, 3> rgb = curveStateColour(state);
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  actor->GetProperty()->SetSpecular(0.4);
  const bool preview = state == CurveState::Preview;
  actor->GetProperty()->SetOpacity(preview ? kPreviewOpacity : 1.0);
  actor->SetPickable(!preview);  // not a curve yet: a pick finds the surface under it
}

/** Writes `points` into `to` (which has as many); false, and nothing touched, when they are
 *  already there: an unmoved curve's tube is not computed again. */
bool writePoints(vtkPoints* to, const std::vector<Eigen::Vector3d>& points) {
  bool same = true;
  for (std::size_t i = 0; i < points.size() && same; ++i) {
    double p[3];
    to->GetPoint(static_cast<vtkIdType>(i), p);
    same = p[0] == points[i].x() && p[1] == points[i].y() && p[2] == points[i].z();
  }
  if (same) return false;
  for (std::size_t i = 0; i < points.size(); ++i)
    to->SetPoint(static_cast<vtkIdType>(i), points[i].x(), points[i].y(), points[i].z());
  to->Modified();
  return true;
}

}  // namespace

bool SurfaceScene::sameCurveStructure(const NetworkDisplay& network) const {
  if (network.curves.size() != curveTubes_.size()) return false;
  for (std::size_t c = 0; c < curveTubes_.size(); ++c)
    if (network.curves[c].points.size() != curveTubes_[c].count || network.curves[c].closed != curveTubes_[c].closed)
      return false;
  return true;
}

void SurfaceScene::rebuildCurves(const NetworkDisplay& network) {
  for (auto& a : curveActors_) renderer_->RemoveActor(a);
  curveActors_.clear();
  curveTubes_.clear();
  for (const auto& curve : network.curves) {
    const auto n = static_cast<vtkIdType>(curve.points.size());
    CurveTube t;
    t.points = vtkSmartPointer<vtkPoints>::New();
    t.points->SetDataTypeToDouble();
    t.points->SetNumberOfPoints(n);
    for (vtkIdType i = 0; i < n; ++i) t.points->SetPoint(i, curve.points[i].x(), curve.points[i].y(), curve.points[i].z());
    vtkNew<vtkPolyLine> line;
    line->GetPointIds()->SetNumberOfIds(curve.closed ? n + 1 : n);
    for (vtkIdType i = 0; i < n; ++i) line->GetPointIds()->SetId(i, i);
    if (curve.closed) line->GetPointIds()->SetId(n, 0);
    vtkNew<vtkCellArray> cells;
    cells->InsertNextCell(line);
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(t.points);
    poly->SetLines(cells);
    t.tube = vtkSmartPointer<vtkTubeFilter>::New();
    t.tube->SetInputData(poly);
    t.tube->SetRadius(network.radius);
    t.tube->SetNumberOfSides(coarse_ ? kInteractiveTubeSides : kTubeSides);
    t.tube->CappingOn();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(t.tube->GetOutputPort());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    styleCurve(actor, curve.state);
    t.count = curve.points.size();
    t.closed = curve.closed;
    t.state = curve.state;
    renderer_->AddActor(actor);
    curveActors_.push_back(actor);
    curveTubes_.push_back(t);
  }
  lastUpdate_ = {static_cast<int>(network.curves.size()), static_cast<int>(network.curves.size())};
}

void SurfaceScene::updateCurves(const NetworkDisplay& network) {
  lastUpdate_ = {0, 0};
  for (std::size_t c = 0; c < curveTubes_.size(); ++c) {
    CurveTube& t = curveTubes_[c];
    const NetworkDisplay::Curve& curve = network.curves[c];
    lastUpdate_.moved += writePoints(t.points, curve.points);
    if (t.tube->GetRadius() != network.radius) t.tube->SetRadius(network.radius);
    if (t.state != curve.state) styleCurve(curveActors_[c], t.state = curve.state);
  }
}

void SurfaceScene::setNetwork(const NetworkDisplay& network) {
  // The same curves with the same point counts (a solver step, a drag, a new highlight): their
  // tubes are updated in place, and only those that moved are computed again.
  if (sameCurveStructure(network)) updateCurves(network);
  else rebuildCurves(network);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(network.radius * 2.2);
  sphere->SetThetaResolution(12);
  sphere->SetPhiResolution(8);
  showGlyphs(connections_, network.connections, sphere);
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(network.radius * 3.5);
  cube->SetYLength(network.radius * 3.5);
  cube->SetZLength(network.radius * 3.5);
  showGlyphs(pins_, network.pins, cube);
  vtkNew<vtkSphereSource> big;
  big->SetRadius(network.radius * 3.0);
  showGlyphs(marker_, network.marker ? std::vector<Eigen::Vector3d>{*network.marker} : std::vector<Eigen::Vector3d>{},
             big);
  glyphsHaveData_[0] = !network.connections.empty();
  glyphsHaveData_[1] = !network.pins.empty();
  glyphsHaveData_[2] = network.marker.has_value();
  applyNetworkVisibility();
}

void SurfaceScene::applyNetworkVisibility() {
  const bool network = !solidShown();
  for (auto& a : curveActors_) a->SetVisibility(network);
  vtkActor* glyphActors[3] = {connections_.Get(), pins_.Get(), marker_.Get()};
  for (int i = 0; i < 3; ++i) glyphActors[i]->SetVisibility(network && glyphsHaveData_[i]);
  solid_->SetVisibility(!network);
  printMarkers_->SetVisibility(!network && printMarkersHaveData_);
  // The print is the tubes alone: the surface they were laid on is not part of it.
  surface_->SetVisibility(hasSurface_ && network);
}

void SurfaceScene::setSolid(std::shared_ptr<const SolidPreview> solid) {
  solidPreview_ = std::move(solid);
  if (solidPreview_) {
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(solidPreview_->data().poly);
    solid_->SetMapper(mapper);
  } else {
    solid_->SetMapper(nullptr);
  }
  applyNetworkVisibility();
}

void SurfaceScene::setSolidShown(bool shown) {
  solidShown_ = shown;
  applyNetworkVisibility();
}

void SurfaceScene::setPrintMarkers(const std::vector<Eigen::Vector3d>& at, double radius) {
  printMarkersHaveData_ = !at.empty() && radius > 0;
  if (printMarkersHaveData_) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(radius);
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(10);
    showGlyphs(printMarkers_, at, sphere);
  }
  applyNetworkVisibility();
}

int SurfaceScene::curveOfActor(vtkProp* actor) const {
  for (std::size_t i = 0; i < curveActors_.size(); ++i)
    if (curveActors_[i].Get() == actor) return static_cast<int>(i);
  return -1;
}

namespace {

/** The limit surface tessellated at `level`, with its exact normals (no normals filter). */
vtkSmartPointer<vtkPolyData> limitPolyData(const core::LimitSurface& surface, int level) {
  const core::LimitTessellation& t = *surface.sharedTessellation(level);
  vtkSmartPointer<vtkPolyData> limit = toPolyData(core::ControlMesh{t.positions, t.triangles});
  vtkNew<vtkDoubleArray> normals;
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(t.normals.rows());
  for (Eigen::Index v = 0; v < t.normals.rows(); ++v) normals->SetTuple3(v, t.normals(v, 0), t.normals(v, 1), t.normals(v, 2));
  limit->GetPointData()->SetNormals(normals);
  return limit;
}

vtkSmartPointer<vtkPolyDataMapper> mapperOf(vtkPolyData* data) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  return mapper;
}

}  // namespace

std::shared_ptr<const SurfaceDrawing> SurfaceScene::prepareSurface(const core::LimitSurface& surface, int level) {
  auto d = std::make_shared<SurfaceDrawing>();
  d->surface = &surface;
  d->level = level;
  d->full = limitPolyData(surface, level);
  // A lighter stand-in for frames drawn while things move, when full frames are slow.
  d->coarse = coarseLevelFor(level) != level ? limitPolyData(surface, coarseLevelFor(level)) : d->full;
  d->control = toPolyData(surface.controlMesh());
  return d;
}

bool SurfaceScene::shows(const core::LimitSurface* surface, int level) const {
  return surface == shownSurface_ && (!surface || level == shownLevel_);
}

void SurfaceScene::setSurface(const core::LimitSurface* surface, int level, std::shared_ptr<const SurfaceDrawing> prepared) {
  if (hasSurface_ && shows(surface, level)) return;
  hasSurface_ = surface != nullptr;
  shownSurface_ = surface;
  shownLevel_ = surface ? level : -1;
  surface_->SetVisibility(hasSurface_ && !solidShown());
  if (!hasSurface_) {
    wireframe_->VisibilityOff();
    return;
  }
  if (!prepared || prepared->surface != surface || prepared->level != level) prepared = prepareSurface(*surface, level);
  fullSurface_ = mapperOf(prepared->full);
  coarseSurface_ = prepared->coarse == prepared->full ? fullSurface_ : mapperOf(prepared->coarse);
  surface_->SetMapper(coarse_ ? coarseSurface_ : fullSurface_);
  applySurfaceField();
  auto wireMapper = mapperOf(prepared->control);
  wireMapper->SetResolveCoincidentTopologyToPolygonOffset();
  wireframe_->SetMapper(wireMapper);
}

void SurfaceScene::setCoarseSurface(bool coarse) {
  coarse_ = coarse;
  if (fullSurface_) surface_->SetMapper(coarse ? coarseSurface_ : fullSurface_);
  for (CurveTube& t : curveTubes_) t.tube->SetNumberOfSides(coarse ? kInteractiveTubeSides : kTubeSides);
}

bool SurfaceScene::coarseSurfaceShown() const {
  return fullSurface_ && coarseSurface_ != fullSurface_ && surface_->GetMapper() == coarseSurface_.Get();
}

void SurfaceScene::setControlMeshVisible(bool visible) { wireframe_->SetVisibility(visible && hasSurface_); }

bool SurfaceScene::controlMeshVisible() const { return wireframe_->GetVisibility() != 0; }

void SurfaceScene::resetCamera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(1.0, 0.8, 1.6);
  cam->SetViewUp(0, 1, 0);
  renderer_->ResetCamera();
  cam->Zoom(1.15);
}

void SurfaceScene::setSurfaceField(const std::vector<double>& perControlVertex, double lo, double hi,
                                   const std::string& title) {
  field_ = perControlVertex;
  fieldLo_ = lo;
  fieldHi_ = hi > lo ? hi : lo + 1e-12;
  fieldBar_->SetTitle(title.c_str());
  applySurfaceField();
}

void SurfaceScene::applySurfaceField() {
  const bool show = hasSurface_ && shownSurface_ && !field_.empty() &&
                    int(field_.size()) == shownSurface_->controlMesh().vertexCount();
  fieldBar_->SetVisibility(show);
  for (vtkPolyDataMapper* m : {fullSurface_.Get(), coarseSurface_.Get()}) {
    if (!m) continue;
    m->SetScalarVisibility(show);
    if (!show) continue;
    vtkPolyData* poly = vtkPolyData::SafeDownCast(m->GetInput());
    const int level = m == fullSurface_.Get() ? shownLevel_ : coarseLevelFor(shownLevel_);
    const core::LimitTessellation& t = *shownSurface_->sharedTessellation(level);
    const core::FaceMatrix& faces = shownSurface_->controlMesh().faces;
    auto values = vtkSmartPointer<vtkDoubleArray>::New();
    values->SetName("field");
    values->SetNumberOfTuples(static_cast<vtkIdType>(t.params.size()));
    for (std::size_t v = 0; v < t.params.size(); ++v) {
      const core::SurfacePoint& p = t.params[v];
      const double value = (1 - p.u - p.v) * field_[faces(p.face, 0)] + p.u * field_[faces(p.face, 1)] +
                           p.v * field_[faces(p.face, 2)];
      values->SetValue(static_cast<vtkIdType>(v), value);
    }
    poly->GetPointData()->AddArray(values);
    poly->GetPointData()->SetActiveScalars("field");
    auto table = vtkSmartPointer<vtkLookupTable>::New();
    table->SetHueRange(0.08, 0.6);  // orange (small) to blue (large), apart from the heatmap's red
    table->SetSaturationRange(0.75, 0.75);
    table->SetTableRange(fieldLo_, fieldHi_);
    table->Build();
    m->SetLookupTable(table);
    m->SetScalarRange(fieldLo_, fieldHi_);
    m->SetScalarModeToUsePointData();
    m->SetColorModeToMapScalars();
    fieldBar_->SetLookupTable(table);
  }
}

void SurfaceScene::setVirtualEdges(const std::vector<ScoredSegment>& edges, double lo, double hi) {
  const bool show = !edges.empty();
  virtualEdges_->SetVisibility(show);
  scalarBar_->SetVisibility(show);
  if (!show) return;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto scores = vtkSmartPointer<vtkDoubleArray>::New();
  scores->SetName("score");
  for (const ScoredSegment& e : edges) {
    if (e.points.size() < 2) continue;
    lines->InsertNextCell(static_cast<vtkIdType>(e.points.size()));
    for (const Eigen::Vector3d& p : e.points) lines->InsertCellPoint(points->InsertNextPoint(p.data()));
    scores->InsertNextValue(e.score);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->GetCellData()->SetScalars(scores);
  if (!(hi > lo)) hi = lo + 1e-12;  // a degenerate interval still draws
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  table->SetHueRange(0.667, 0.0);  // blue (sound) to red (weak)
  table->SetTableRange(lo, hi);
  table->Build();
  // Scores above the range are saturated in a darker red, and the bar says how high they go:
  // the interval usually stops short of the few highest scores so the rest are not all blue.
  double highest = lo;
  for (const ScoredSegment& e : edges) highest = std::max(highest, e.score);
  const bool above = highest > hi;
  table->SetUseAboveRangeColor(above);
  table->SetAboveRangeColor(0.55, 0.0, 0.0, 1.0);
  scalarBar_->SetDrawAboveRangeSwatch(above);
  scalarBarTitle_ = above ? "score\nmax " + formatScore(highest) : std::string("score");
  scalarBar_->SetTitle(scalarBarTitle_.c_str());
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  mapper->SetLookupTable(table);
  mapper->SetScalarModeToUseCellData();
  mapper->SetScalarRange(lo, hi);
  mapper->ScalarVisibilityOn();
  virtualEdges_->SetMapper(mapper);
  scalarBar_->SetLookupTable(table);
}

std::string SurfaceScene::scalarBarTitle() const { return scalarBarTitle_; }

bool SurfaceScene::virtualEdgesVisible() const { return virtualEdges_->GetVisibility() != 0; }

void SurfaceScene::setModeShape(const std::vector<std::vector<Eigen::Vector3d>>& polylines) {
  modeShape_->SetVisibility(!polylines.empty());
  if (!polylines.empty()) modeShape_->SetMapper(linesMapper(polylines));
}

vtkSmartPointer<vtkPolyDataMapper> SurfaceScene::linesMapper(const std::vector<std::vector<Eigen::Vector3d>>& polylines) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& line : polylines) {
    if (line.size() < 2) continue;
    lines->InsertNextCell(static_cast<vtkIdType>(line.size()));
    for (const Eigen::Vector3d& p : line) lines->InsertCellPoint(points->InsertNextPoint(p.data()));
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(poly);
  return mapper;
}

bool SurfaceScene::modeShapeVisible() const { return modeShape_->GetVisibility() != 0; }

}  // namespace cw::views
