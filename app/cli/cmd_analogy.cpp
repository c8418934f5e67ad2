// curvework-cli analogy: a library curve B styled by the example pair A : A' (Curve
// Analogies, seed paper 002_*, section 3), written as a new curve B'.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "core/analogy/library_analogy.h"
#include "core/library/library_curve.h"
#include "core/library/svg_io.h"
#include "core/util/input_error.h"

#include <cmath>

namespace cw::app::cli {
namespace {

core::LibraryCurve firstCurve(const QString& path) {
  core::SvgImportOptions keepFrame;  // A and A' were drawn in one frame: no normalising apart
  keepFrame.normalize = false;
  const std::vector<core::LibraryCurve> curves = core::importSvg(path.toStdString(), keepFrame);
  return curves.front();  // importSvg refuses a file without shapes
}

bool readNumber(const QCommandLineParser& parser, const QCommandLineOption& o, double& value) {
  if (!parser.isSet(o)) return true;
  bool ok = false;
  value = parser.value(o).toDouble(&ok);
  return ok;
}

}  // namespace

int runAnalogy(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Curve Analogies: the example pair A, A' (A' is A changed, with as many control points) teaches a filter, "
      "and the first curve of B.svg becomes B', written as a new library curve. Each sample of B takes the change "
      "A' - A of the example sample whose neighbourhood (and the B' built so far) looks most like its own after the "
      "best rotation.");
  parser.addPositionalArgument("A.svg", "The example before the change.");
  parser.addPositionalArgument("A2.svg", "The example after the change.");
  parser.addPositionalArgument("B.svg", "The curve to change.");
  const QCommandLineOption out("out", "SVG file for B'.", "B2.svg");
  const QCommandLineOption spacing("spacing", "Sample spacing h, about a quarter of the example's feature size "
                                              "(default: 1% of A's length).", "H");
  const QCommandLineOption width("width", "Neighbourhood half width w in samples (default 4).", "W");
  const QCommandLineOption kappa("kappa", "Coherence: prefer going on where the last sample copied from, within "
                                          "(1 + kappa) of the best match (default 1).", "K");
  parser.addOptions({out, spacing, width, kappa});
  if (int rc = parseOrExit(parser, "analogy", args, 3, 3); rc >= 0) return rc;
  if (!parser.isSet(out)) return usageError("analogy", "--out B2.svg is required");
  core::AnalogyOptions o;
  double w = o.halfWidth;
  if (!readNumber(parser, spacing, o.spacing) || !readNumber(parser, kappa, o.kappa) || !readNumber(parser, width, w) ||
      w != std::floor(w) || !(w >= 1 && w <= core::kMaxHalfWidth))
    return usageError("analogy", "--spacing and --kappa take numbers, --width a whole number from 1 to " +
                                     std::to_string(core::kMaxHalfWidth));
  o.halfWidth = static_cast<int>(w);
  try {
    const QStringList files = parser.positionalArguments();
    const core::LibraryCurve a = firstCurve(files[0]), aPrime = firstCurve(files[1]), b = firstCurve(files[2]);
    core::AnalogyResult r;
    const core::LibraryCurve result = core::analogyOfCurve(a, aPrime, b, o, &r);
    core::exportCurveSvg(result, parser.value(out).toStdString());
    std::printf("wrote %s: '%s', %zu samples at spacing %.4g\n", qPrintable(parser.value(out)), result.name.c_str(),
                r.filtered.size(), r.target.size() > 1 ? (r.target[1] - r.target[0]).norm() : 0.0);
    return 0;
  } catch (const std::exception& e) {
    return fail("analogy", e.what());
  }
}

}  // namespace cw::app::cli
