#include "core/library/svg_io.h"

#include "core/library/svg_path.h"
#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <optional>
#include <set>
#include <sstream>
#include <tinyxml2.h>

namespace cw::core {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using tinyxml2::XMLElement;

std::string localName(const XMLElement* e) {
  const std::string n = e->Name();
  const auto colon = n.find(':');
  return colon == std::string::npos ? n : n.substr(colon + 1);
}

/** How errors name an element: <path id="leaf"> (line 12). */
std::string describe(const XMLElement* e) {
  std::string s = "<";  // appended piecewise: "<" + string trips GCC 12's -Wrestrict (a false positive)
  s += localName(e);
  if (const char* id = e->Attribute("id")) s.append(" id=\"").append(id).append("\"");
  return s.append("> (line ").append(std::to_string(e->GetLineNum())).append(")");
}

bool hidden(const XMLElement* e) {
  if (const char* d = e->Attribute("display"); d && std::strcmp(d, "none") == 0) return true;
  const char* style = e->Attribute("style");
  if (!style) return false;
  std::string s;
  for (const char* c = style; *c; ++c)
    if (!std::isspace(static_cast<unsigned char>(*c))) s += *c;
  return s.find("display:none") != std::string::npos;
}

/** An SVG length attribute in user units (px). Absolute units are converted; relative ones
 *  (%, em) need a viewport and a font, so they are refused. */
double length(const XMLElement* e, const char* attr, double fallback) {
  const char* v = e->Attribute(attr);
  if (!v) return fallback;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  std::string unit = end ? std::string(end) : std::string();
  while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
  static const std::pair<const char*, double> units[] = {{"", 1},           {"px", 1},      {"mm", 96 / 25.4},
                                                         {"cm", 96 / 2.54}, {"in", 96},     {"pt", 96 / 72.0},
                                                         {"pc", 16}};
  if (end != v && std::isfinite(x))
    for (const auto& [name, factor] : units)
      if (unit == name) return x * factor;
  throw InputError(describe(e) + ": " + attr + "=\"" + v + "\" is not a length in absolute units");
}

/** SVG user units per curve unit, as curveToSvg writes them. */
constexpr double kSvgUnitsPerCurveUnit = 100.0;

struct Walker {
  std::string source;
  SvgImportOptions options;
  std::vector<LibraryCurve> curves;
  std::set<std::string> names;
  int unnamed = 0;

  std::string curveName(const XMLElement* e) {
    std::string base;
    if (const char* label = e->Attribute("inkscape:label")) base = label;
    else if (const char* id = e->Attribute("id")) base = id;
    else base = source + " " + std::to_string(++unnamed);
    std::string name = base;
    for (int k = 2; names.count(name); ++k) name = base + " " + std::to_string(k);
    names.insert(name);
    return name;
  }

  void add(const XMLElement* e, const Matrix3d& m, const std::vector<PathPoints>& subpaths) {
    for (const PathPoints& sp : subpaths) {
      LibraryCurve c;
      c.closed = sp.closed;
      c.spline = SplineType::CatmullRom;
      for (const Vector2d& p : sp.points) {
        const Eigen::Vector3d q = m * Eigen::Vector3d(p.x(), p.y(), 1.0);
        c.controlPoints.emplace_back(q.x(), -q.y());  // SVG is y down, the editor y up
      }
      Vector2d lo = c.controlPoints.front(), hi = lo;
      for (const Vector2d& p : c.controlPoints) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      if (!((hi - lo).maxCoeff() > 0)) continue;  // collapsed to a point, e.g. by scale(0)
      if (options.normalize) {
        normalizeCurve(c);
      } else {
        for (Vector2d& p : c.controlPoints) p /= kSvgUnitsPerCurveUnit;
      }
      c.name = curveName(e);
      curves.push_back(std::move(c));
    }
  }

  std::vector<PathPoints> parse(const XMLElement* e, const char* attr, const std::string& d) {
    try {
      return parsePathData(d);
    } catch (const PathDataError& err) {
      throw InputError(describe(e) + ": " + attr + ": " + err.what());
    }
  }

  std::vector<PathPoints> parseKeepingWhatCameBefore(const XMLElement* e, const std::string& d) {
    std::optional<PathDataError> stopped;
    std::vector<PathPoints> points = parsePathData(d, &stopped);
    if (stopped && options.warnings)
      options.warnings->push_back(describe(e) + ": d: " + stopped->what() +
                                  (points.empty() ? "; nothing before it to keep" : "; kept what comes before it"));
    return points;
  }

  static std::string num(double v) {
    std::ostringstream s;
    s << std::setprecision(17) << v;
    return s.str();
  }

  void shape(const XMLElement* e, const std::string& tag, const Matrix3d& m) {
    if (tag == "path") {
      const char* d = e->Attribute("d");
      if (!d) throw InputError(describe(e) + ": missing the d attribute");
      add(e, m, options.strict ? parse(e, "d", d) : parseKeepingWhatCameBefore(e, d));
    } else if (tag == "polygon" || tag == "polyline") {
      const char* pts = e->Attribute("points");
      if (!pts) throw InputError(describe(e) + ": missing the points attribute");
      PathPoints sp;
      try {
        sp.points = parsePointList(pts);
      } catch (const PathDataError& err) {
        throw InputError(describe(e) + ": points: " + err.what());
      }
      sp.closed = tag == "polygon";
      std::string d;
      for (const Vector2d& p : sp.points) d += (d.empty() ? "M" : " L") + num(p.x()) + " " + num(p.y());
      if (sp.closed && !d.empty()) d += " Z";
      add(e, m, parse(e, "points", d));
    } else if (tag == "line") {
      const std::string d = "M" + num(length(e, "x1", 0)) + " " + num(length(e, "y1", 0)) + " L" +
                            num(length(e, "x2", 0)) + " " + num(length(e, "y2", 0));
      add(e, m, parse(e, "x1 y1 x2 y2", d));
    } else if (tag == "circle" || tag == "ellipse") {
      const double cx = length(e, "cx", 0), cy = length(e, "cy", 0);
      const double rx = tag == "circle" ? length(e, "r", 0) : length(e, "rx", 0);
      const double ry = tag == "circle" ? rx : length(e, "ry", 0);
      if (rx < 0 || ry < 0) throw InputError(describe(e) + ": a negative radius");
      if (rx == 0 || ry == 0) return;  // not rendered, per the specification
      // Two half arcs: 45-degree steps, so 8 points, as the arc rule gives any arc.
      const std::string r = num(rx) + " " + num(ry);
      const std::string d = "M" + num(cx + rx) + " " + num(cy) + " A" + r + " 0 0 1 " + num(cx - rx) + " " +
                            num(cy) + " A" + r + " 0 0 1 " + num(cx + rx) + " " + num(cy) + " Z";
      add(e, m, parse(e, "cx cy r", d));
    } else if (tag == "rect") {
      const double x = length(e, "x", 0), y = length(e, "y", 0);
      const double w = length(e, "width", 0), h = length(e, "height", 0);
      if (w < 0 || h < 0) throw InputError(describe(e) + ": a negative width or height");
      if (w == 0 || h == 0) return;
      double rx = length(e, "rx", -1), ry = length(e, "ry", -1);
      if (rx < 0) rx = ry;
      if (ry < 0) ry = rx;
      rx = std::min(std::max(rx, 0.0), w / 2);
      ry = std::min(std::max(ry, 0.0), h / 2);
      std::string d;
      if (rx > 0 && ry > 0) {
        const std::string a = " A" + num(rx) + " " + num(ry) + " 0 0 1 ";
        d = "M" + num(x + rx) + " " + num(y) + " H" + num(x + w - rx) + a + num(x + w) + " " + num(y + ry) +
            " V" + num(y + h - ry) + a + num(x + w - rx) + " " + num(y + h) + " H" + num(x + rx) + a + num(x) +
            " " + num(y + h - ry) + " V" + num(y + ry) + a + num(x + rx) + " " + num(y) + " Z";
      } else {
        d = "M" + num(x) + " " + num(y) + " H" + num(x + w) + " V" + num(y + h) + " H" + num(x) + " Z";
      }
      add(e, m, parse(e, "x y width height", d));
    }
  }

  void walk(const XMLElement* parent, const Matrix3d& parentMatrix) {
    static const std::set<std::string> containers{"g", "a", "svg", "switch"};
    static const std::set<std::string> shapes{"path", "polygon", "polyline", "line", "circle", "ellipse", "rect"};
    for (const XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = localName(e);
      const bool container = containers.count(tag) > 0;
      if ((!container && !shapes.count(tag)) || hidden(e)) continue;  // defs, metadata, text, ...
      Matrix3d m = parentMatrix;
      if (const char* t = e->Attribute("transform")) {
        try {
          m = m * parseTransform(t);
        } catch (const PathDataError& err) {
          throw InputError(describe(e) + ": transform: " + err.what());
        }
      }
      if (tag == "svg") {  // a nested viewport is placed at its x, y
        Matrix3d shift = Matrix3d::Identity();
        shift(0, 2) = length(e, "x", 0);
        shift(1, 2) = length(e, "y", 0);
        m = m * shift;
      }
      if (container) walk(e, m);
      else shape(e, tag, m);
    }
  }
};

}  // namespace

std::vector<LibraryCurve> importSvgText(const std::string& text, const std::string& sourceName,
                                        const SvgImportOptions& options) {
  std::vector<std::string> warnings;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    throw InputError("malformed SVG (XML) at line " + std::to_string(doc.ErrorLineNum()) + ": " +
                     doc.ErrorStr());
  const XMLElement* root = doc.RootElement();
  if (!root || localName(root) != "svg")
    throw InputError("not an SVG document (the root element is <" + std::string(root ? root->Name() : "") + ">)");
  Walker w;
  w.source = sourceName.empty() ? "curve" : sourceName;
  w.options = options;
  w.options.warnings = &warnings;
  Matrix3d m = Matrix3d::Identity();
  if (const char* t = root->Attribute("transform")) {
    try {
      m = parseTransform(t);
    } catch (const PathDataError& err) {
      throw InputError(describe(root) + ": transform: " + err.what());
    }
  }
  w.walk(root, m);
  if (w.curves.empty())
    throw InputError("the SVG holds no paths or shapes to import" + (warnings.empty() ? "" : " (" + warnings.front() + ")"));
  if (options.warnings) options.warnings->insert(options.warnings->end(), warnings.begin(), warnings.end());
  return std::move(w.curves);
}

std::vector<LibraryCurve> importSvg(const std::string& path, const SvgImportOptions& options) {
  const std::string text = readWholeFile(path);
  const std::filesystem::path p(path);
  try {
    return importSvgText(text, p.stem().string(), options);
  } catch (const InputError& e) {
    throw InputError(p.filename().string() + ": " + e.what());
  }
}

std::string curveToSvg(const LibraryCurve& curve) {
  const SplineShape shape(curve);
  auto svgPoint = [&](const Vector2d& p) { return Vector2d(kSvgUnitsPerCurveUnit * p.x(), -kSvgUnitsPerCurveUnit * p.y()); };
  // The Bezier hulls contain the curve: their box, with a margin, is the view box.
  Vector2d lo = svgPoint(shape.point(0)), hi = lo;
  std::ostringstream d;
  d << std::setprecision(15);
  d << "M " << lo.x() << " " << lo.y();
  for (int k = 0; k < shape.segmentCount(); ++k) {
    const auto b = shape.bezier(k);
    d << " C";
    for (int i = 1; i < 4; ++i) {
      // A closed curve ends exactly where it began, so the importer sees the loop close.
      const bool closing = curve.closed && i == 3 && k + 1 == shape.segmentCount();
      const Vector2d q = closing ? svgPoint(shape.point(0)) : svgPoint(b[static_cast<std::size_t>(i)]);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      d << " " << q.x() << " " << q.y();
    }
  }
  if (curve.closed) d << " Z";
  const double margin = 0.05 * std::max((hi - lo).maxCoeff(), 1.0);
  lo.array() -= margin;
  hi.array() += margin;
  std::string id;
  for (char c : curve.name) id += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) id = "curve_" + id;
  std::string title;
  for (char c : curve.name) {
    if (c == '&') title += "&amp;";
    else if (c == '<') title += "&lt;";
    else if (c == '>') title += "&gt;";
    else if (c == '"') title += "&quot;";
    else title += c;
  }
  std::ostringstream svg;
  svg << std::setprecision(15);
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\"\n"
      << "     xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" viewBox=\"" << lo.x() << " " << lo.y() << " "
      << (hi - lo).x() << " " << (hi - lo).y() << "\">\n"
      << "  <title>" << title << "</title>\n"
      << "  <path id=\"" << id << "\" inkscape:label=\"" << title << "\" fill=\"none\" stroke=\"black\" stroke-width=\"" << 0.01 * kSvgUnitsPerCurveUnit
      << "\" d=\"" << d.str() << "\"/>\n"
      << "</svg>\n";
  return svg.str();
}

void exportCurveSvg(const LibraryCurve& curve, const std::string& path) {
  writeFileAtomically(path, curveToSvg(curve));
}

}  // namespace cw::core
