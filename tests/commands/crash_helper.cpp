// A process for the crash tests to kill (tests/commands/crash_test.cpp):
//   crash_helper save-loop DIR  writes DIR/a.ref and DIR/b.ref (two versions of a large project),
//                               then saves them to DIR/p.cwk in turn, forever
//   crash_helper live-solve DIR a live solve on the sample project, autosaving into DIR every
//                               100 ms; prints "autosaved" after each autosave
#include "commands/autosave.h"
#include "commands/document.h"
#include "commands/live_solver.h"
#include "core/project/project.h"
#include "core/util/atomic_file.h"

#include <QCoreApplication>
#include <cstdio>
#include <string>

using namespace cw;

namespace {

constexpr int kLibraryCopies = 1200;

int saveLoop(const std::string& dir) {
  core::Project p = core::loadProject(CURVEWORK_TEST_DATA_DIR "/solver/stuck_connection.cwk");
  // A large project (about a megabyte, more than a packed bunny), so that kills land inside saves.
  const std::vector<core::LibraryCurve> library = p.library.curves;
  for (int copy = 0; copy < kLibraryCopies; ++copy)
    for (core::LibraryCurve c : library) {
      c.name.append(" ").append(std::to_string(copy));
      p.library.curves.push_back(c);
    }
  core::Project other = p;
  other.parameters.modelSizeMm += 1.0;
  const std::string a = core::projectToJson(p), b = core::projectToJson(other);
  core::writeFileAtomically(dir + "/a.ref", a);
  core::writeFileAtomically(dir + "/b.ref", b);
  std::puts("ready");
  std::fflush(stdout);
  for (long i = 0;; ++i) core::writeFileAtomically(dir + "/p.cwk", i % 2 ? b : a);
}

int liveSolve(const std::string& dir, int argc, char** argv) {
  QCoreApplication app(argc, argv);
  commands::Document doc;
  doc.open(CURVEWORK_TEST_DATA_DIR "/solver/stuck_connection.cwk");
  core::ProjectParameters changed = doc.project().parameters;  // unsaved work, so autosave runs
  changed.modelSizeMm += 1.0;
  doc.setParameters(changed);
  commands::Autosave autosave(doc, QString::fromStdString(dir), 100);
  QObject::connect(&autosave, &commands::Autosave::autosaved, [] {
    std::puts("autosaved");
    std::fflush(stdout);
  });
  commands::LiveSolver solver;
  QObject::connect(&solver, &commands::LiveSolver::stepped, [&] {
    if (const auto s = solver.latestSnapshot()) doc.setNetworkLive(s->network);  // as a layout mode does
  });
  std::vector<int> all;
  for (int c = 0; c < doc.network().curveCount(); ++c) all.push_back(c);
  solver.start(doc.surface(), doc.network(), all);
  return app.exec();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  const std::string mode = argv[1];
  if (mode == "save-loop") return saveLoop(argv[2]);
  if (mode == "live-solve") return liveSolve(argv[2], argc, argv);
  return 2;
}
