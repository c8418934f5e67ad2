// `curvework-cli limit`: the Loop limit surface at given surface points, as JSON. Public
// interface (docs/cli-limit.md): keep the keys stable.
#include "app/cli/cli_commands.h"
#include "app/cli/cli_support.h"
#include "app/cli/load_surface.h"
#include "core/surface/limit_surface.h"
#include "core/util/input_error.h"

#include <QFile>
#include <QTextStream>

#include <iostream>
#include <nlohmann/json.hpp>

namespace cw::app::cli {
namespace {

/** "k u v" (spaces, tabs or commas between) to a surface point; `where` names it in errors. */
core::SurfacePoint parsePoint(const QString& text, const std::string& where) {
  const QStringList parts = text.split(QRegularExpression("[\\s,]+"), Qt::SkipEmptyParts);
  if (parts.size() != 3)
    throw core::InputError(where + ": expected three numbers 'face u v', got '" + text.trimmed().toStdString() + "'");
  bool ok = false;
  core::SurfacePoint p;
  p.face = parts[0].toInt(&ok);
  if (!ok) throw core::InputError(where + ": the face index '" + parts[0].toStdString() + "' is not an integer");
  p.u = parts[1].toDouble(&ok);
  if (!ok) throw core::InputError(where + ": u '" + parts[1].toStdString() + "' is not a number");
  p.v = parts[2].toDouble(&ok);
  if (!ok) throw core::InputError(where + ": v '" + parts[2].toStdString() + "' is not a number");
  return p;
}

/** One point per line; blank lines and lines starting with '#' are skipped. "-" is stdin. */
std::vector<core::SurfacePoint> readPoints(const QString& path) {
  QFile file;
  if (path == "-") {
    if (!file.open(stdin, QIODevice::ReadOnly | QIODevice::Text)) throw core::InputError("cannot read standard input");
  } else {
    file.setFileName(path);
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text))
      throw core::InputError(path.toStdString() + ": cannot open (" + file.errorString().toStdString() + ")");
  }
  std::vector<core::SurfacePoint> points;
  QTextStream in(&file);
  const std::string name = path == "-" ? "standard input" : path.toStdString();
  for (int line = 1; !in.atEnd(); ++line) {
    const QString text = in.readLine().trimmed();
    if (text.isEmpty() || text.startsWith('#')) continue;
    points.push_back(parsePoint(text, name + " line " + std::to_string(line)));
  }
  if (points.empty()) throw core::InputError(name + ": no points (one 'face u v' per line)");
  return points;
}

nlohmann::ordered_json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int runLimit(const QStringList& args) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Evaluates the Loop limit surface of a mesh (.obj .off .ply .stl) or project (.cwk) at surface points "
      "(triangle k, barycentric u, v with u, v >= 0, u + v <= 1; corner 0 at (0,0), corner 1 at (1,0), corner 2 "
      "at (0,1)) and prints JSON: position, first and second derivatives with respect to (u, v), unit normal.");
  parser.addPositionalArgument("mesh", "Mesh or project file.");
  const QCommandLineOption at("at", "A surface point \"k u v\". Repeat for more points.", "k u v");
  const QCommandLineOption pointsFile("points", "File with one \"k u v\" per line ('#' comments; - for stdin).",
                                      "FILE");
  const QCommandLineOption repair = repairOption();
  parser.addOptions({at, pointsFile, repair});
  if (int rc = parseOrExit(parser, "limit", args, 1, 1); rc >= 0) return rc;
  if (parser.isSet(at) == parser.isSet(pointsFile)) {
    std::fprintf(stderr, "curvework-cli limit: give either --at \"k u v\" (repeatable) or --points FILE\n");
    return 2;
  }
  try {
    std::vector<core::SurfacePoint> points;
    if (parser.isSet(at)) {
      const QStringList values = parser.values(at);
      for (int i = 0; i < values.size(); ++i)
        points.push_back(parsePoint(values[i], "--at '" + values[i].toStdString() + "'"));
    } else {
      points = readPoints(parser.value(pointsFile));
    }
    const std::string meshPath = parser.positionalArguments().first().toStdString();
    const core::LimitSurface surface(loadSurface(meshPath, parser.isSet(repair)).mesh);
    std::vector<core::SurfaceEval> evals(points.size());
    surface.evaluate(points, evals);
    nlohmann::ordered_json out = {{"mesh", meshPath}, {"faces", surface.faceCount()}, {"points", nlohmann::ordered_json::array()}};
    for (std::size_t i = 0; i < points.size(); ++i) {
      const core::SurfaceEval& e = evals[i];
      out["points"].push_back({{"face", points[i].face},
                               {"u", points[i].u},
                               {"v", points[i].v},
                               {"position", vec(e.x)},
                               {"x_u", vec(e.xu)},
                               {"x_v", vec(e.xv)},
                               {"x_uu", vec(e.xuu)},
                               {"x_uv", vec(e.xuv)},
                               {"x_vv", vec(e.xvv)},
                               {"normal", vec(e.normal)}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  } catch (const core::InputError& e) {
    return fail("limit", e.what());
  }
}

}  // namespace cw::app::cli
