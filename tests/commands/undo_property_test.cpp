// Undo is exact: 10,000 random sequences of document edits (library edits, placing, moving,
// connecting, pinning, locking and deleting curves, parameters, mesh imports), interleaved with
// undo, redo, save and reopen. Undoing everything gives the starting document and redoing
// everything the final one, both compared as saved bytes; a refused edit changes nothing, and
// reopening a saved project gives its saved bytes back.
#include "commands/document.h"
#include "core/library/presets.h"
#include "core/project/project.h"
#include "core/solver/curve_placement.h"
#include "core/solver/embedding_surface.h"
#include "core/surface/limit_surface.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <Eigen/Geometry>
#include <QTemporaryDir>
#include <QUndoStack>
#include <gtest/gtest.h>

#include <functional>
#include <random>

using namespace cw;

namespace {

constexpr int kSequences = 10000;
constexpr int kMaxSteps = 12;
// Past these sizes only deletions are drawn, so the document stays small and the run quick.
constexpr int kMaxLibraryCurves = 10;
constexpr int kMaxNetworkCurves = 6;

std::string bytes(const core::Project& p) { return core::projectToJson(p); }
std::string bytes(const commands::Document& doc) { return bytes(doc.project()); }

class Sequences {
public:
  Sequences() : rng_(2026) {}
  commands::Document doc;
  std::mt19937 rng_;
  std::vector<std::string> log;
  QTemporaryDir dir;

  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }

  void networkEdit(const char* what, const std::function<void(core::Network&)>& change) {
    const core::Network before = doc.network();
    core::Network after = before;
    change(after);
    doc.setNetworkLive(after);
    doc.commitNetworkEdit(before, what);
  }

  void placeCurve() {
    const auto surface = doc.surface();
    if (!surface) return;
    core::LimitSurfaceEmbedding embedding(*surface);
    const core::SurfacePoint at{pick(surface->faceCount()), 0.3, 0.3};
    const Eigen::Vector3d n = surface->evaluate(at).normal;
    core::EmbeddedCurve c = core::makeEmbeddedCurve(embedding, at, n.unitOrthogonal(), core::regularPolygon(10), true,
                                                    0.02 * surface->scale());
    c.targetScale = 1.0;
    networkEdit("Place", [&](core::Network& net) { net.addCurve(c); });
  }

  void libraryStep() {
    const int n = doc.library().size();
    switch (n == 0 ? 0 : n >= kMaxLibraryCurves ? 3 : pick(8)) {
      case 0: doc.addPresetCurve(QString::fromStdString(core::presetNames()[pick(static_cast<int>(core::presetNames().size()))])); break;
      case 1: doc.duplicateLibraryCurve(pick(n)); break;
      case 2: doc.renameLibraryCurve(pick(n), QString("name %1").arg(pick(1000))); break;
      case 3: doc.deleteLibraryCurve(pick(n)); break;
      case 4: doc.moveLibraryCurve(pick(n), pick(n)); break;
      case 5: doc.addControlPoint(pick(n), {uniform(-1, 1), uniform(-1, 1)}); break;
      case 6: doc.moveControlPoint(pick(n), 0, {uniform(-1, 1), uniform(-1, 1)}, pick(1 << 30)); break;
      default: doc.setCurveClosed(pick(n), pick(2) == 1); break;
    }
  }

  void networkStep() {
    const int n = doc.network().curveCount();
    switch (n == 0 ? 0 : n >= kMaxNetworkCurves ? 5 : pick(7)) {
      case 0: placeCurve(); break;
      case 1:
        networkEdit("Move", [&](core::Network& net) {
          const int c = pick(n);
          std::vector<core::SurfacePoint> pts = net.curve(c).points;
          for (core::SurfacePoint& p : pts) p.u = std::min(p.u + 1e-3, 1.0 - p.v);  // a small slide
          net.setCurveState(c, pts, net.curve(c).scale * uniform(0.9, 1.1));
        });
        break;
      case 2:
        networkEdit("Connect", [&](core::Network& net) {
          const int a = pick(n), b = pick(n);
          net.addConnection({a, 0.0, b, net.curve(b).rest.length * uniform(0, 1)});
        });
        break;
      case 3:
        networkEdit("Pin", [&](core::Network& net) {
          const int c = pick(n), v = pick(static_cast<int>(net.curve(c).points.size()));
          net.addPin({c, v, net.curve(c).points[static_cast<std::size_t>(v)]});
        });
        break;
      case 4: networkEdit("Lock", [&](core::Network& net) { const int c = pick(n); net.setLocked(c, !net.isLocked(c)); }); break;
      case 5: networkEdit("Delete", [&](core::Network& net) { net.removeCurve(pick(n)); }); break;
      default: networkEdit("Target", [&](core::Network& net) { net.setTargetScale(pick(n), uniform(0.5, 2.0)); }); break;
    }
  }

  void otherStep() {
    static const char* meshes[] = {"icosphere.obj", "disk.obj", "torus.obj"};
    switch (pick(3)) {
      case 0: {
        core::ProjectParameters p = doc.project().parameters;
        p.modelSizeMm = uniform(10, 200);
        doc.setParameters(p);
        break;
      }
      case 1: doc.importMesh(QString::fromStdString(test::sampleFile(meshes[pick(3)]))); break;
      default: doc.setParameters({-1.0, 100, 3}); break;  // refused
    }
  }

  /** One random step; a refused edit must leave the document as it was. */
  void step() {
    const core::Project before = doc.project();
    const int kind = pick(10);
    log.push_back(std::to_string(kind));
    try {
      if (kind < 3) libraryStep();
      else if (kind < 6) networkStep();
      else if (kind < 7) otherStep();
      else if (kind < 8) doc.undoStack()->undo();
      else if (kind < 9) doc.undoStack()->redo();
      else doc.save(dir.filePath("s.cwk"));
    } catch (const core::InputError&) {
      ASSERT_TRUE(doc.project() == before) << "a refused edit changed the document";
    }
  }
};

}  // namespace

TEST(UndoProperty, UndoingEverythingGivesTheStartAndRedoingItTheEnd) {
  Sequences s;
  s.doc.importMesh(QString::fromStdString(test::sampleFile("icosphere.obj")));
  int reopened = 0, steps = 0;
  for (int seq = 0; seq < kSequences; ++seq) {
    s.log.clear();
    if (seq % 50 == 49) {  // save and reopen: a new history starts from the file
      const std::string saved = bytes(s.doc);
      s.doc.save(s.dir.filePath("r.cwk"));
      s.doc.open(s.dir.filePath("r.cwk"));
      ASSERT_EQ(bytes(s.doc), saved) << "reopening changed the document";
      ASSERT_EQ(core::readWholeFile(s.dir.filePath("r.cwk").toStdString()), saved);
      ++reopened;
    }
    s.doc.undoStack()->clear();
    const core::Project start = s.doc.project();
    const int n = 1 + s.pick(kMaxSteps);
    for (int i = 0; i < n; ++i) {
      s.step();
      if (::testing::Test::HasFatalFailure()) FAIL() << "sequence " << seq;
    }
    steps += n;
    // The sequence may end after undos, so "the end" is a position in the history, not its top.
    const core::Project end = s.doc.project();
    const int endIndex = s.doc.undoStack()->index();
    while (s.doc.undoStack()->canUndo()) s.doc.undoStack()->undo();
    ASSERT_EQ(bytes(s.doc), bytes(start)) << "sequence " << seq;
    while (s.doc.undoStack()->index() < endIndex) s.doc.undoStack()->redo();
    ASSERT_EQ(bytes(s.doc), bytes(end)) << "sequence " << seq;
    while (s.doc.undoStack()->canRedo()) s.doc.undoStack()->redo();  // and back, from the top
    while (s.doc.undoStack()->index() > endIndex) s.doc.undoStack()->undo();
    ASSERT_EQ(bytes(s.doc), bytes(end)) << "sequence " << seq;
  }
  RecordProperty("steps", steps);
  RecordProperty("reopened", reopened);
}
