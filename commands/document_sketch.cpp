// The Document's sketch: live changes during a tool's drag, and the undo steps.
#include "commands/document.h"
#include "commands/mesh_commands.h"
#include "commands/sketch_commands.h"
#include "core/mesh/mesh_validation.h"
#include "core/solver/network_transfer.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

namespace cw::commands {
namespace {

constexpr const char* kSketchSource = "sketch";  ///< the mesh source of a surface filled from the sketch

}  // namespace

SketchEditCommand::SketchEditCommand(Document& doc, core::Sketch before, core::Sketch after, const QString& text)
    : doc_(doc), before_(std::move(before)), after_(std::move(after)) {
  setText(text);
}

void SketchEditCommand::redo() { doc_.replaceSketch(after_); }
void SketchEditCommand::undo() { doc_.replaceSketch(before_); }

void Document::setSketchLive(core::Sketch sketch) {
  core::validateSketch(sketch);
  replaceSketch(sketch);
}

void Document::commitSketchEdit(const core::Sketch& before, const QString& text) {
  if (before == project_.sketch) return;
  undo_.push(new SketchEditCommand(*this, before, project_.sketch, text));
}

void Document::setSketch(core::Sketch sketch, const QString& text) {
  core::validateSketch(sketch);
  if (sketch == project_.sketch) return;
  undo_.push(new SketchEditCommand(*this, project_.sketch, std::move(sketch), text));
}

void Document::useSketchAsSurface(const core::ControlMesh& mesh, SketchSurfaceNetwork network) {
  core::validateControlMesh(mesh);
  const QString text = tr("Use Sketch as Base Surface");
  if (network == SketchSurfaceNetwork::Clear || project_.mesh.empty()) {
    core::MeshImportResult result;
    result.mesh = mesh;
    importMeshResult(std::move(result), QString::fromLatin1(kSketchSource), nullptr, false, text);
    return;
  }
  auto to = std::make_shared<const core::LimitSurface>(mesh);
  const std::shared_ptr<const core::LimitSurface> from = surface();  // built now if not yet
  core::Network kept = core::transferNetwork(project_.network, *from, *to);  // throws: nothing changed
  // The kept curves were laid out for this rod radius: unlike an import, the parameters stay.
  // The sizing field was per vertex of the old mesh, so it goes as on an import.
  SurfaceState after{mesh, kSketchSource, std::move(kept), project_.parameters, std::move(to), {}};
  undo_.push(new ImportMeshCommand(*this, currentSurfaceState(), std::move(after), {}, text));
}

void Document::reshapeSurface(const core::ControlMesh& mesh, std::shared_ptr<const core::LimitSurface> surface,
                              core::Network network, const QString& text) {
  core::validateControlMesh(mesh);
  if (network.faceCount() != mesh.faceCount())
    throw core::InputError("the kept network belongs to another surface (" + std::to_string(network.faceCount()) +
                           " faces for a mesh of " + std::to_string(mesh.faceCount()) + ")");
  if (surface && surface->faceCount() != mesh.faceCount())
    throw core::InputError("the limit surface given is not the reshaped mesh's");
  SurfaceState after{mesh, project_.meshSource, std::move(network), project_.parameters, std::move(surface), {}};
  undo_.push(new ImportMeshCommand(*this, currentSurfaceState(), std::move(after), {}, text));
}

void Document::replaceSketch(const core::Sketch& sketch) {
  project_.sketch = sketch;
  emit sketchChanged();
}

}  // namespace cw::commands
