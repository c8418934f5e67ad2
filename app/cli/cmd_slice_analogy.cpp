// curvework-cli slice-analogy: a mesh (or a project's base surface) reshaped by an example
// pair through families of slice curves (Slice Analogies, seed paper 002_*, section 4).
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/analogy/library_analogy.h"
#include "core/analogy/region_file.h"
#include "core/analogy/slice_analogy.h"
#include "core/library/svg_io.h"
#include "core/mesh/mesh_export.h"
#include "core/mesh/mesh_import.h"
#include "core/project/project.h"
#include "core/solver/network_transfer.h"
#include "core/solver/work_pool.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

#include <chrono>
#include <cmath>
#include <filesystem>

namespace cw::app::cli {
namespace {

/** --example takes two files; QCommandLineParser takes one value per option, so they are
 *  taken out first. Returns false when --example is not followed by two arguments. */
bool takeExample(QStringList& args, QStringList& example) {
  const qsizetype at = args.indexOf("--example");
  if (at < 0) return true;
  if (at + 2 >= args.size() || args[at + 1].startsWith("--") || args[at + 2].startsWith("--")) return false;
  example = {args[at + 1], args[at + 2]};
  args.remove(at, 3);
  return true;
}

bool number(const QCommandLineParser& p, const QCommandLineOption& o, double& value) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  value = p.value(o).toDouble(&ok);
  return ok && std::isfinite(value);
}

bool whole(const QCommandLineParser& p, const QCommandLineOption& o, int& value) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  value = p.value(o).toInt(&ok);
  return ok;
}

struct Options {
  QCommandLineOption planes{"planes", "A slice family: parallel:DIR:COUNT, parallel:DIR:every=SPACING, rotating:AXIS:COUNT or silhouette:DIR (DIR x, y, z "
                                      "or a,b,c); repeat for several families.", "FAMILY"};
  QCommandLineOption out{"out", "result.obj (the reshaped mesh) or P.cwk (the project with it as its base surface; "
                                "the curve network kept by closest point).", "FILE"};
  QCommandLineOption radius{"radius", "Radius of influence r_c of every slice (default: half of each family's plane spacing).", "R"};
  QCommandLineOption region{"region", "JSON {\"vertices\": [...]}: the control vertices that may move; slices are cut to them.", "FILE"};
  QCommandLineOption level{"level", "Loop refinements before slicing (0 to 4, default 2).", "L"};
  QCommandLineOption length{"example-length", "A's length on the surface (default: 1/4 of the bounding-box diagonal).", "L"};
  QCommandLineOption spacing{"spacing", "Sample spacing h (default: 1/100 of A's length on the surface).", "H"};
  QCommandLineOption width{"width", "Neighbourhood half width w in samples (default 4).", "W"};
  QCommandLineOption kappa{"kappa", "Coherence factor (default 1).", "K"};
  QCommandLineOption anySide{"any-side", "Allow alignments that put the example's changes on the surface's other side "
                                         "(bumps may become dips)."};
  QCommandLineOption threads{"threads", "Threads (default: every hardware thread). The result does not depend on it.", "N"};
};

/** Fills `o` from the options; an empty string, or the usage error. */
std::string readOptions(const QCommandLineParser& p, const Options& opt, core::SliceAnalogyOptions& o) {
  for (const QString& f : p.values(opt.planes)) o.families.push_back(core::parseSliceFamily(f.toStdString()));
  if (o.families.empty()) return "--planes FAMILY is required (e.g. parallel:z:30)";
  o.threads = core::WorkPool::hardwareThreads();
  double w = o.analogy.halfWidth;
  if (!number(p, opt.radius, o.radius) || !number(p, opt.length, o.exampleLength) || !number(p, opt.spacing, o.analogy.spacing) ||
      !number(p, opt.kappa, o.analogy.kappa) || !number(p, opt.width, w) || w != std::floor(w) || !whole(p, opt.level, o.level) ||
      !whole(p, opt.threads, o.threads))
    return "--radius, --example-length, --spacing and --kappa take numbers; --width, --level and --threads whole numbers";
  if (p.isSet(opt.radius) && !(o.radius > 0)) return "--radius must be positive";
  if (p.isSet(opt.spacing) && !(o.analogy.spacing > 0)) return "--spacing must be positive";
  if (!(w >= 1 && w <= core::kMaxHalfWidth)) return "--width must be 1 to " + std::to_string(core::kMaxHalfWidth);
  if (o.threads < 1) return "--threads must be at least 1";
  o.analogy.halfWidth = static_cast<int>(w);
  o.analogy.keepNormalSide = !p.isSet(opt.anySide);
  return {};
}

core::LibraryCurve firstCurveOf(const QString& path) {
  core::SvgImportOptions keepFrame;  // A and A' were drawn in one frame: no normalising apart
  keepFrame.normalize = false;
  return core::importSvg(path.toStdString(), keepFrame).front();  // importSvg refuses a file without shapes
}

}  // namespace

int runSliceAnalogy(const QStringList& arguments) {
  QStringList args = arguments, example;
  if (!takeExample(args, example)) return usageError("slice-analogy", "--example takes two files: A.svg A2.svg");
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Slice Analogies: the surface is refined, cut into families of slice curves, each slice B filtered into B' by "
      "the example pair (--example A.svg A2.svg: A' is A changed, with as many control points), and the surface moved "
      "to follow the filtered slices (seed paper 002_*, section 4).");
  parser.addPositionalArgument("input", "A mesh file or a .cwk project.");
  const Options opt;
  parser.addOptions({opt.planes, opt.out, opt.radius, opt.region, opt.level, opt.length, opt.spacing, opt.width, opt.kappa,
                     opt.anySide, opt.threads});
  if (int rc = parseOrExit(parser, "slice-analogy", args, 1, 1); rc >= 0) return rc;
  if (example.isEmpty()) return usageError("slice-analogy", "--example A.svg A2.svg is required");
  if (!parser.isSet(opt.out)) return usageError("slice-analogy", "--out result.obj or P.cwk is required");
  const std::string outPath = parser.value(opt.out).toStdString(), ext = std::filesystem::path(outPath).extension().string();
  if (ext != ".obj" && ext != ".cwk") return usageError("slice-analogy", "--out must name an .obj or .cwk file");
  try {
    core::SliceAnalogyOptions o;
    if (const std::string e = readOptions(parser, opt, o); !e.empty()) return usageError("slice-analogy", e);
    const std::string input = parser.positionalArguments()[0].toStdString();
    const bool isProject = std::filesystem::path(input).extension() == ".cwk";
    core::Project project = isProject ? core::loadProject(input) : core::Project{};
    if (!isProject) {
      project.mesh = core::importMesh(input).mesh;
      project.meshSource = std::filesystem::path(input).filename().string();
    }
    if (parser.isSet(opt.region)) o.region = core::readRegionFile(parser.value(opt.region).toStdString(), project.mesh.vertexCount());
    const auto [pa, pap] = core::examplePolylines(firstCurveOf(example[0]), firstCurveOf(example[1]));
    const auto start = std::chrono::steady_clock::now();
    const core::SliceAnalogyResult r = core::applySliceAnalogy(project.mesh, pa, pap, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (ext == ".obj") {
      core::writeObj(r.deformed, outPath, "reshaped by Slice Analogies");
    } else {
      if (project.network.curveCount() > 0)
        project.network = core::transferNetwork(project.network, core::LimitSurface(project.mesh), core::LimitSurface(r.deformed));
      else
        project.network = core::Network(r.deformed.faceCount());
      project.mesh = r.deformed;
      project.sizing.clear();  // per vertex of the old mesh
      core::saveProject(project, outPath);
    }
    std::printf("{\"slices\": %d, \"skipped\": %d, \"vertices\": %d, \"moved\": %d, \"largestMove\": %.6g, \"seconds\": %.3f, "
                "\"phases\": {\"refine\": %.3f, \"slice\": %.3f, \"analogies\": %.3f, \"deform\": %.3f}, \"threads\": %d}\n",
                r.slices, r.skipped, r.deformed.vertexCount(), r.moved, r.largestMove, seconds, r.refineSeconds, r.sliceSeconds,
                r.filterSeconds, r.deformSeconds, o.threads);
    return 0;
  } catch (const std::exception& e) {
    return fail("slice-analogy", e.what());
  }
}

}  // namespace cw::app::cli
