// curvework-cli: the batch interface. Subcommands, each with --help; JSON where it reports
// figures; exit 1 and one line on stderr on bad input.
#include "app/cli/cli_commands.h"

#include <QCoreApplication>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <new>

namespace {

struct Subcommand {
  int (*run)(const QStringList&);
  const char* summary;
};

const std::map<std::string, Subcommand>& subcommands() {
  static const std::map<std::string, Subcommand> table{
      {"info", {cw::app::cli::runInfo, "JSON facts about a mesh or project"}},
      {"render", {cw::app::cli::runRender, "offscreen render of a mesh or project to PNG"}},
      {"limit", {cw::app::cli::runLimit, "the limit surface at surface points, as JSON"}},
      {"library", {cw::app::cli::runLibrary, "curve libraries: import-svg, list, presets"}},
      {"demo", {cw::app::cli::runDemo, "the headless main job on the bundled sample"}},
      {"pack", {cw::app::cli::runPack, "deformable packing of circles on any mesh or project, with statistics"}},
      {"pack-sphere", {cw::app::cli::runPackSphere, "the circle-packing experiment of Table 1, with statistics"}},
      {"analyze", {cw::app::cli::runAnalyze, "structural analysis: modes, virtual edges, weak spots (JSON)"}},
      {"probe", {cw::app::cli::runProbe, "load probing: peak relative displacements between curves (JSON)"}},
      {"repair", {cw::app::cli::runRepair, "a mesh's repairable defects fixed, written as OBJ"}},
      {"sketch", {cw::app::cli::runSketch, "strokes drawn into a project's sketch, woven into its curves"}},
      {"analogy", {cw::app::cli::runAnalogy, "a library curve styled by an example pair (Curve Analogies), as SVG"}},
      {"slice-analogy", {cw::app::cli::runSliceAnalogy, "a mesh reshaped by an example pair through its slice curves (Slice Analogies)"}},
      {"export-sketch", {cw::app::cli::runExportSketch, "the sketch as IGES curves and spline patches, or its surface as a mesh"}},
      {"export", {cw::app::cli::runExport, "the network as one printable solid (STL, OBJ, PLY, 3MF) and its report"}},
  };
  return table;
}

void printUsage(std::FILE* to) {
  std::fprintf(to, "usage: curvework-cli <command> [options]\n\ncommands:\n");
  for (const auto& [name, sub] : subcommands()) std::fprintf(to, "  %-14s %s\n", name.c_str(), sub.summary);
  std::fprintf(to, "\n'curvework-cli <command> --help' describes each one.\n");
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName("curvework-cli");
  QCoreApplication::setApplicationVersion(CURVEWORK_VERSION);
  const QStringList args = QCoreApplication::arguments().mid(1);
  if (args.isEmpty() || args.first() == "--help" || args.first() == "-h" || args.first() == "help") {
    printUsage(args.isEmpty() ? stderr : stdout);
    return args.isEmpty() ? 2 : 0;
  }
  if (args.first() == "--version") {
    std::printf("curvework-cli %s\n", CURVEWORK_VERSION);
    return 0;
  }
  const auto it = subcommands().find(args.first().toStdString());
  if (it == subcommands().end()) {
    std::fprintf(stderr, "curvework-cli: unknown command '%s'\n", qPrintable(args.first()));
    printUsage(stderr);
    return 2;
  }
  // Commands catch bad input themselves; this keeps anything else from aborting the program.
  try {
    return it->second.run(args.mid(1));
  } catch (const std::bad_alloc&) {
    // Say what was being worked on: the command's first file argument.
    QString file;
    for (const QString& a : args.mid(1))
      if (!a.startsWith('-')) {
        file = a;
        break;
      }
    std::fprintf(stderr, "curvework-cli %s: out of memory%s\n", qPrintable(args.first()),
                 file.isEmpty() ? "" : qPrintable(" while working on " + file));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curvework-cli %s: %s\n", qPrintable(args.first()), e.what());
  }
  return 1;
}
