// SVG import: files written the way Inkscape and Illustrator write them import to control
// points worked out here by hand (Bernstein polynomials, arc centres, composed transforms),
// without the importer's own parsing code. Malformed files give errors naming the element and
// the position in the path string.
#include "core/library/curve_sampling.h"
#include "core/library/presets.h"
#include "core/library/svg_io.h"
#include "core/util/input_error.h"
#include "tests/test_paths.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

using namespace cw::core;
using Eigen::Vector2d;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

using Map = std::function<Vector2d(const Vector2d&)>;

Vector2d cubic(Vector2d p0, Vector2d p1, Vector2d p2, Vector2d p3, double t) {
  const double s = 1 - t;
  return s * s * s * p0 + 3 * s * s * t * p1 + 3 * s * t * t * p2 + t * t * t * p3;
}
Vector2d quad(Vector2d p0, Vector2d p1, Vector2d p2, double t) {
  return (1 - t) * (1 - t) * p0 + 2 * (1 - t) * t * p1 + t * t * p2;
}
/** Point at angle th on the circle or ellipse (centre c, radii rx, ry, unrotated). */
Vector2d onEllipse(Vector2d c, double rx, double ry, double th) {
  return c + Vector2d(rx * std::cos(th), ry * std::sin(th));
}

/** The normalisation the importer promises: box centred on the origin, larger side 1. */
std::vector<Vector2d> normalised(std::vector<Vector2d> pts) {
  Vector2d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double size = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  for (auto& p : pts) p = (p - (lo + hi) / 2) / size;
  return pts;
}

std::vector<Vector2d> expected(const std::vector<Vector2d>& svgPoints, const Map& toEditor) {
  std::vector<Vector2d> out;
  for (const auto& p : svgPoints) out.push_back(toEditor(p));
  return normalised(out);
}

void expectPoints(const LibraryCurve& c, const std::vector<Vector2d>& want) {
  ASSERT_EQ(c.controlPoints.size(), want.size()) << c.name;
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_LT((c.controlPoints[i] - want[i]).norm(), 1e-9) << c.name << " point " << i << ": "
                                                          << c.controlPoints[i].transpose() << " vs "
                                                          << want[i].transpose();
}

std::string importError(const std::string& file, bool strict = true) {
  try {
    SvgImportOptions o;
    o.strict = strict;
    importSvg(cw::test::dataFile("svg/" + file), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(SvgImport, InkscapeFileWithNestedGroupTransformsRelativeCommandsAndArcs) {
  const auto curves = importSvg(cw::test::dataFile("svg/inkscape_like.svg"));
  // The path in <defs> and the layer hidden with display:none are not imported.
  ASSERT_EQ(curves.size(), 3u);

  // Layer translate(10,20) after group rotate(90,50,50), i.e. (x, y) -> (100 - y + 10, x + 20),
  // then SVG's y-down flipped to the editor's y-up.
  const Map scrollMap = [](const Vector2d& p) { return Vector2d(110 - p.y(), -(p.x() + 20)); };
  const Vector2d a0(10, 10), a1(10, 4), a2(22, 4), a3(22, 10);  // m + relative c
  const Vector2d b1(22, 16), b2(34, 16), b3(34, 10);            // s: first handle mirrored
  const LibraryCurve& scroll = curves[0];
  EXPECT_EQ(scroll.name, "Scroll");  // inkscape:label wins over the id
  EXPECT_TRUE(scroll.closed);
  EXPECT_EQ(scroll.spline, SplineType::CatmullRom);
  expectPoints(scroll, expected({a0, cubic(a0, a1, a2, a3, 1. / 3), cubic(a0, a1, a2, a3, 2. / 3), a3,
                                 cubic(a3, b1, b2, b3, 1. / 3), cubic(a3, b1, b2, b3, 2. / 3), b3,
                                 {34, 19}, {22, 19}, {22, 16}},
                                scrollMap));

  const Map layerMap = [](const Vector2d& p) { return Vector2d(p.x() + 10, -(p.y() + 20)); };
  // A 10 10 0 0 1 20 0 from the origin: half circle about (10, 0), sweep positive, 45-degree steps.
  const LibraryCurve& arch = curves[1];
  EXPECT_EQ(arch.name, "arch");
  EXPECT_FALSE(arch.closed);
  std::vector<Vector2d> archPts{{0, 0}};
  for (int j = 1; j <= 4; ++j) archPts.push_back(onEllipse({10, 0}, 10, 10, M_PI + j * M_PI / 4));
  expectPoints(arch, expected(archPts, layerMap));

  // Relative elliptic arc (large, negative sweep) about (120, 50), then q and a smooth t.
  const LibraryCurve& bay = curves[2];
  EXPECT_EQ(bay.name, "bay");
  std::vector<Vector2d> bayPts{{100, 50}};
  for (int j = 1; j <= 4; ++j) bayPts.push_back(onEllipse({120, 50}, 20, 10, M_PI - j * M_PI / 4));
  const Vector2d q0(140, 50), q1(150, 30), q2(160, 50), t1(170, 70), t2(180, 50);
  for (double t : {1. / 3, 2. / 3}) bayPts.push_back(quad(q0, q1, q2, t));
  bayPts.push_back(q2);
  for (double t : {1. / 3, 2. / 3}) bayPts.push_back(quad(q2, t1, t2, t));
  bayPts.push_back(t2);
  expectPoints(bay, expected(bayPts, layerMap));
}

TEST(SvgImport, IllustratorFileWithCompactNumbersShapesAndMatrix) {
  const auto curves = importSvg(cw::test::dataFile("svg/illustrator_like.svg"));
  ASSERT_EQ(curves.size(), 4u);
  const Map flip = [](const Vector2d& p) { return Vector2d(p.x(), -p.y()); };

  // M20.5,40c-10.5,0-20.5-10-20.5-20.5C0,9,10,0,20.5,0 : numbers run together on signs.
  const LibraryCurve& hook = curves[0];
  EXPECT_EQ(hook.name, "illustrator_like 1");  // no id: named after the file
  EXPECT_FALSE(hook.closed);
  const Vector2d h0(20.5, 40), h1(10, 40), h2(0, 30), h3(0, 19.5), k1(0, 9), k2(10, 0), k3(20.5, 0);
  expectPoints(hook, expected({h0, cubic(h0, h1, h2, h3, 1. / 3), cubic(h0, h1, h2, h3, 2. / 3), h3,
                               cubic(h3, k1, k2, k3, 1. / 3), cubic(h3, k1, k2, k3, 2. / 3), k3},
                              flip));

  EXPECT_TRUE(curves[1].closed);
  expectPoints(curves[1], expected({{150, 10}, {190, 10}, {170, 44.5}}, flip));

  // <ellipse> under matrix(a b c d e f): 8 points, 45 degrees apart, then the matrix.
  const double a = 0.7071, b = -0.7071, c = 0.7071, d = 0.7071, e = -41.4214, f = 100;
  const Map matrixFlip = [&](const Vector2d& p) {
    return Vector2d(a * p.x() + c * p.y() + e, -(b * p.x() + d * p.y() + f));
  };
  std::vector<Vector2d> ellipsePts;
  for (int j = 0; j < 8; ++j) ellipsePts.push_back(onEllipse({100, 100}, 40, 20, j * M_PI / 4));
  EXPECT_TRUE(curves[2].closed);
  expectPoints(curves[2], expected(ellipsePts, matrixFlip));

  // a5,5 0 1120,0 : compact flags; radius 5 is too small for a 20-wide arc and grows to 10.
  std::vector<Vector2d> loopPts{{60, 150}};
  for (int j = 1; j <= 4; ++j) loopPts.push_back(onEllipse({70, 150}, 10, 10, M_PI + j * M_PI / 4));
  loopPts.push_back({79.5, 139.5});
  EXPECT_TRUE(curves[3].closed);
  expectPoints(curves[3], expected(loopPts, flip));
}

TEST(SvgImport, CurvesComeInNormalisedWithTheirAspectKept) {
  for (const auto& c : importSvg(cw::test::dataFile("svg/illustrator_like.svg"))) {
    Vector2d lo = c.controlPoints[0], hi = lo;
    for (const auto& p : c.controlPoints) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_NEAR((hi - lo).maxCoeff(), 1.0, 1e-12) << c.name;
    EXPECT_LT(((hi + lo) / 2).norm(), 1e-12) << c.name;
  }
  // The polygon is 40 wide and 34.5 high: the aspect survives.
  const auto curves = importSvg(cw::test::dataFile("svg/illustrator_like.svg"));
  Vector2d lo = curves[1].controlPoints[0], hi = lo;
  for (const auto& p : curves[1].controlPoints) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR((hi - lo).y() / (hi - lo).x(), 34.5 / 40, 1e-12);
}

TEST(SvgImport, MalformedPathDataNamesTheElementAndThePosition) {
  const std::string e = importError("bad_number.svg");
  EXPECT_THAT(e, HasSubstr("bad_number.svg"));
  EXPECT_THAT(e, HasSubstr("<path id=\"broken\"> (line 4)"));
  EXPECT_THAT(e, HasSubstr("expected a number"));
  EXPECT_THAT(e, HasSubstr("at character 14"));
  EXPECT_THAT(e, HasSubstr("near \"x 30\""));

  EXPECT_THAT(importError("no_moveto.svg"), HasSubstr("must begin with a moveto (M or m) at character 1"));
  const std::string arc = importError("bad_arc_flag.svg");
  EXPECT_THAT(arc, HasSubstr("<path id=\"arc\"> (line 3)"));
  EXPECT_THAT(arc, HasSubstr("expected an arc flag 0 or 1 (large-arc flag) at character 16"));
  EXPECT_THAT(importError("unknown_command.svg"), HasSubstr("unknown path command 'B' at character 15"));
}

TEST(SvgImport, MalformedDocumentsAndTransformsAreNamed) {
  const std::string t = importError("bad_transform.svg");
  EXPECT_THAT(t, HasSubstr("<g> (line 2): transform:"));
  EXPECT_THAT(t, HasSubstr("rotate takes 1 or 3 numbers, not 2"));
  EXPECT_THAT(importError("unclosed.svg"), HasSubstr("malformed SVG (XML) at line"));
  EXPECT_THAT(importError("no_shapes.svg"), HasSubstr("holds no paths or shapes"));
  EXPECT_THAT(importError("not_svg.svg"), HasSubstr("not an SVG document"));
  EXPECT_THAT(importError("missing.svg"), HasSubstr("no such file"));
}

TEST(SvgImport, StrictlyAFileWithOneBadPathImportsNothing) {
  // bad_number.svg has a good path before the broken one: strict import is all or nothing.
  std::vector<LibraryCurve> got{LibraryCurve{}};
  SvgImportOptions strict;
  strict.strict = true;
  EXPECT_THROW(got = importSvg(cw::test::dataFile("svg/bad_number.svg"), strict), InputError);
  EXPECT_EQ(got.size(), 1u);
}

TEST(SvgImport, ABadPathKeepsWhatComesBeforeTheErrorAndIsNamedInAWarning) {
  // As a browser draws it: the segments before the failing command, here a truncated path.
  std::vector<std::string> warnings;
  SvgImportOptions o;
  o.warnings = &warnings;
  const auto curves = importSvgText(R"(<svg xmlns="http://www.w3.org/2000/svg">
  <path id="cut" d="M 0 0 L 10 0 L 10 10 L 0 10 L 0 5 C 3"/>
</svg>)", "t", o);
  ASSERT_EQ(curves.size(), 1u);
  EXPECT_EQ(curves[0].name, "cut");
  EXPECT_EQ(curves[0].controlPoints.size(), 5u);  // the corners before the broken curveto
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("<path id=\"cut\"> (line 2): d: expected a number"));
  EXPECT_THAT(warnings[0], HasSubstr("kept what comes before it"));
  // bad_number.svg: the good path stays, the broken one had too little before its error.
  warnings.clear();
  const auto kept = importSvg(cw::test::dataFile("svg/bad_number.svg"), o);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].name, "good");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("<path id=\"broken\"> (line 4)"));
  EXPECT_THAT(warnings[0], HasSubstr("nothing before it to keep"));
  // Nothing left at all: refused, with the reason.
  EXPECT_THAT(importError("no_moveto.svg", false), HasSubstr("holds no paths or shapes to import (<path"));
}

TEST(SvgImport, PathGrammarCornerCases) {
  // Implicit lineto after moveto, exponents, a leading-dot number, repeated commands and a
  // second subpath after Z: one curve per subpath.
  const auto curves = importSvgText(
      "<svg xmlns='http://www.w3.org/2000/svg'><path id='p' d='m0 0 10 0 0 1e1 z M 100 100 l .5.5 h10 10'/></svg>", "t");
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].name, "p");
  EXPECT_EQ(curves[1].name, "p 2");
  EXPECT_TRUE(curves[0].closed);
  expectPoints(curves[0], expected({{0, 0}, {10, 0}, {10, 10}}, [](const Vector2d& p) { return Vector2d(p.x(), -p.y()); }));
  EXPECT_FALSE(curves[1].closed);
  expectPoints(curves[1], expected({{100, 100}, {100.5, 100.5}, {110.5, 100.5}, {120.5, 100.5}},
                                   [](const Vector2d& p) { return Vector2d(p.x(), -p.y()); }));
}

TEST(SvgExport, ExportedCurveImportsToPointsOnTheSameSpline) {
  for (const std::string name : {"Heart", "Circle", "Wave"}) {
    const LibraryCurve c = makePreset(name);
    const auto path = std::filesystem::temp_directory_path() / ("curvework_export_" + name + ".svg");
    exportCurveSvg(c, path.string());
    const auto back = importSvg(path.string());
    std::filesystem::remove(path);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].name, name);
    EXPECT_EQ(back[0].closed, c.closed);
    // The export writes each segment as an exact Bezier; the import takes its thirds and end.
    const SplineShape shape(c);
    std::vector<Vector2d> want{shape.point(0)};
    for (int k = 0; k < shape.segmentCount(); ++k)
      for (double u : {1. / 3, 2. / 3, 1.0}) want.push_back(shape.point(k + u));
    if (c.closed) want.pop_back();  // the end of the last segment is the start again
    expectPoints(back[0], normalised(want));
  }
}
