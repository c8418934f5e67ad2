#include "core/sketch/iges_export.h"

#include "core/util/atomic_file.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>

namespace cw::core {
namespace {

// Fixed-format layout (IGES 5.3, section 2.1): 80-column records, section letter in column 73
// and a seven-digit sequence number in 74-80.
constexpr int kTextColumns = 72;       // data columns of the S, G and D records
constexpr int kParameterColumns = 64;  // P data; column 65 blank, 66-72 the DE back-pointer
constexpr int kNumberColumns = 7;
constexpr int kFieldColumns = 8;  // a Directory Entry field
constexpr int kMaxSequence = 9999999;

constexpr int kDegree = 3;
constexpr int kCurveEntity = 126, kSurfaceEntity = 128;
constexpr const char* kStatus = "00000000";  // visible, independent, geometry, top-down

constexpr const char* kSystemId = "Curvework";
constexpr const char* kPreprocessorVersion = "Curvework IGES writer 1.0";
constexpr int kIntegerBits = 32;
constexpr int kSingleMaxPower = 38, kSingleDigits = 6;
constexpr int kDoubleMaxPower = 308, kDoubleDigits = 15;
constexpr int kLineWeightGradations = 1;
constexpr double kMaxLineWidth = 0.01;
constexpr double kMinResolution = 1e-6;
constexpr int kVersionFlag53 = 11, kNoDraftingStandard = 0;
constexpr std::size_t kTimestampLength = 15;  // YYYYMMDD.HHNNSS
constexpr std::size_t kTimestampDot = 8;

std::string integer(long long v) { return std::to_string(v); }

/** Shortest round-trip digits, always with a decimal point and an upper-case exponent: IGES
 *  tells reals from integers by the point. */
std::string real(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  std::string s(buffer, result.ptr);
  std::replace(s.begin(), s.end(), 'e', 'E');
  if (s.find('.') != std::string::npos) return s;
  const std::size_t exponent = std::min(s.find('E'), s.size());
  return s.substr(0, exponent) + "." + s.substr(exponent);
}

/** An IGES string nHtext; IGES text is ASCII, so other bytes become '?'. Empty strings are
 *  written as defaulted (empty) parameters. */
std::string hollerith(std::string text) {
  if (text.empty()) return {};
  for (char& c : text)
    if (c < ' ' || c > '~') c = '?';
  return integer(static_cast<long long>(text.size())) + "H" + text;
}

std::string rightJustified(const std::string& s, int width) {
  return s.size() >= static_cast<std::size_t>(width) ? s : std::string(width - s.size(), ' ') + s;
}

/** Columns 73-80 of a record. */
std::string sectionTag(char section, int sequence) {
  if (sequence > kMaxSequence) throw InputError("the export is too large for an IGES file");
  return section + rightJustified(integer(sequence), kNumberColumns);
}

// Copies rather than resizing a by-value argument: GCC 12 misreads the moved-from short string
// of the latter as an overflow (-Wstringop-overflow).
std::string padded(const std::string& data, int width) {
  std::string out = data.substr(0, static_cast<std::size_t>(width));
  out.append(static_cast<std::size_t>(width) - out.size(), ' ');
  return out;
}

/** Packs parameters, each followed by its delimiter, into lines of `width` columns. A number
 *  never straddles two lines; only a string too long for one line continues on the next. */
std::vector<std::string> packParameters(const std::vector<std::string>& params, int width) {
  std::vector<std::string> lines(1);
  for (std::size_t i = 0; i < params.size(); ++i) {
    std::string token = params[i] + (i + 1 < params.size() ? "," : ";");
    if (lines.back().size() + token.size() > static_cast<std::size_t>(width) &&
        token.size() <= static_cast<std::size_t>(width))
      lines.emplace_back();
    while (lines.back().size() + token.size() > static_cast<std::size_t>(width)) {
      const std::size_t room = width - lines.back().size();
      lines.back() += token.substr(0, room);
      token.erase(0, room);
      lines.emplace_back();
    }
    lines.back() += token;
  }
  return lines;
}

struct Entity {
  int type = 0;
  std::vector<std::string> params;  // starting with the type number
  std::string label;                // with the subscript, names the entity in the DE
  int subscript = 0;
  double largest = 0;  // coordinate magnitude, for the Global section
};

void appendReals(std::vector<std::string>& params, const std::vector<double>& values) {
  for (double v : values) params.push_back(real(v));
}

void appendPoints(Entity& e, const std::vector<Eigen::Vector3d>& points, double scale) {
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d q = scale * p;
    e.largest = std::max(e.largest, q.cwiseAbs().maxCoeff());
    appendReals(e.params, {q.x(), q.y(), q.z()});
  }
}

void requireFinite(const std::vector<Eigen::Vector3d>& points, const std::string& what, double scale) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw InputError(what + " control point " + std::to_string(i) + " is not finite");
    if (!(scale * points[i]).allFinite())
      throw InputError(what + " control point " + std::to_string(i) + " overflows at the units scale");
  }
}

void validateCurve(const SketchCurve& curve, int index, double scale) {
  const std::string what = "curve " + std::to_string(index);
  const int least = curve.closed ? kMinClosedControlPoints : kMinOpenControlPoints;
  if (curve.count() < least)
    throw InputError(what + " has " + std::to_string(curve.count()) + " control points; a" +
                     (curve.closed ? " closed" : "n open") + " curve needs at least " + std::to_string(least));
  requireFinite(curve.control, what, scale);
}

void validateSurface(const SplineSurface& surface, int index, double scale) {
  const std::string what = "surface " + std::to_string(index);
  const std::string grid = std::to_string(surface.countU) + " x " + std::to_string(surface.countV);
  if (surface.countU < kDegree + 1 || surface.countV < kDegree + 1)
    throw InputError(what + " has a " + grid + " control grid; it needs at least 4 in each direction");
  if (surface.control.size() != static_cast<std::size_t>(surface.countU) * static_cast<std::size_t>(surface.countV))
    throw InputError(what + " has " + std::to_string(surface.control.size()) + " control points for a " + grid +
                     " grid");
  requireFinite(surface.control, what, scale);
}

/** The clamped uniform knots 0,0,0,0,1,...,m,m,m,m of `count` control points. */
std::vector<double> clampedKnots(int count) {
  const int m = count - kDegree;
  std::vector<double> knots;
  for (int k = 0; k < count + kDegree + 1; ++k) knots.push_back(std::clamp(k - kDegree, 0, m));
  return knots;
}

/** Entity 126. A closed curve becomes the unclamped uniform spline over knots -3..n+3 whose
 *  last three control points repeat the first three: on [0, n] it is the periodic curve. */
Entity curveEntity(const SketchCurve& curve, int index, double scale) {
  validateCurve(curve, index, scale);
  const int n = curve.count();
  std::vector<Eigen::Vector3d> control = curve.control;
  std::vector<double> knots = clampedKnots(n);
  if (curve.closed) {
    control.insert(control.end(), curve.control.begin(), curve.control.begin() + kDegree);
    knots.clear();
    for (int k = -kDegree; k <= n + kDegree; ++k) knots.push_back(k);
  }
  const int upper = static_cast<int>(control.size()) - 1;  // K
  const int closedFlag = curve.closed ? 1 : 0;
  Entity e{kCurveEntity, {integer(kCurveEntity)}, "CURVE", index};
  // K, M, then PROP1 non-planar (no normal claimed), PROP2 closed, PROP3 polynomial, PROP4 periodic.
  for (int v : {upper, kDegree, 0, closedFlag, 1, closedFlag}) e.params.push_back(integer(v));
  appendReals(e.params, knots);
  appendReals(e.params, std::vector<double>(control.size(), 1.0));
  appendPoints(e, control, scale);
  appendReals(e.params, {0.0, curve.parameterEnd()});
  appendReals(e.params, {0.0, 0.0, 0.0});  // the unit normal, unused for a non-planar curve
  return e;
}

/** Entity 128: polynomial, open and non-periodic in both directions, u index fastest. */
Entity surfaceEntity(const SplineSurface& surface, int index, double scale) {
  validateSurface(surface, index, scale);
  Entity e{kSurfaceEntity, {integer(kSurfaceEntity)}, "SURFACE", index};
  // K1, K2, M1, M2, then PROP1..PROP5: open, open, polynomial, non-periodic, non-periodic.
  for (int v : {surface.countU - 1, surface.countV - 1, kDegree, kDegree, 0, 0, 1, 0, 0})
    e.params.push_back(integer(v));
  appendReals(e.params, clampedKnots(surface.countU));
  appendReals(e.params, clampedKnots(surface.countV));
  appendReals(e.params, std::vector<double>(surface.control.size(), 1.0));
  appendPoints(e, surface.control, scale);
  appendReals(e.params, {0.0, surface.endU(), 0.0, surface.endV()});
  return e;
}

std::string unitsName(IgesUnits units) {
  switch (units) {
    case IgesUnits::Inch: return "INCH";
    case IgesUnits::Millimetre: return "MM";
    case IgesUnits::Foot: return "FT";
    case IgesUnits::Metre: return "M";
    case IgesUnits::Centimetre: return "CM";
  }
  throw InputError("unknown IGES units flag " + std::to_string(static_cast<int>(units)));
}

/** The caller's timestamp, checked, or the current UTC time. */
std::string timestampOf(const IgesOptions& options) {
  if (options.timestamp.empty()) {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char buffer[kTimestampLength + 1];
    std::strftime(buffer, sizeof buffer, "%Y%m%d.%H%M%S", &utc);
    return buffer;
  }
  const std::string& s = options.timestamp;
  bool ok = s.size() == kTimestampLength;
  for (std::size_t i = 0; ok && i < s.size(); ++i)
    ok = i == kTimestampDot ? s[i] == '.' : std::isdigit(static_cast<unsigned char>(s[i])) != 0;
  if (!ok) throw InputError("the IGES timestamp \"" + s + "\" is not of the form YYYYMMDD.HHNNSS");
  return s;
}

/** The 25 Global section parameters (the 26th, the application protocol, is left out). */
std::vector<std::string> globalParameters(const IgesOptions& o, const std::string& stamp, double largest) {
  return {hollerith(","), hollerith(";"), hollerith(o.productName), hollerith(o.fileName), hollerith(kSystemId),
          hollerith(kPreprocessorVersion), integer(kIntegerBits), integer(kSingleMaxPower), integer(kSingleDigits),
          integer(kDoubleMaxPower), integer(kDoubleDigits), hollerith(o.productName), real(1.0),
          integer(static_cast<int>(o.units)), hollerith(unitsName(o.units)), integer(kLineWeightGradations),
          real(kMaxLineWidth), hollerith(stamp), real(kMinResolution), real(largest), hollerith(o.author),
          hollerith(o.organisation), integer(kVersionFlag53), integer(kNoDraftingStandard), hollerith(stamp)};
}

std::string field(const std::string& s) { return rightJustified(s, kFieldColumns); }
std::string field(long long v) { return field(integer(v)); }

/** An entity's two Directory Entry records (section 2.2.4.4) and its Parameter Data records,
 *  each pointing at the other. */
void appendEntity(std::vector<std::string>& d, std::vector<std::string>& p, const Entity& e) {
  const int seq = static_cast<int>(d.size()) + 1;
  const std::vector<std::string> lines = packParameters(e.params, kParameterColumns);
  d.push_back(field(e.type) + field(static_cast<long long>(p.size()) + 1) + field(0) + field(0) + field(0) +
              field(0) + field(0) + field(0) + field(kStatus) + sectionTag('D', seq));
  d.push_back(field(e.type) + field(0) + field(0) + field(static_cast<long long>(lines.size())) + field(0) +
              field("") + field("") + field(e.label) + field(e.subscript) + sectionTag('D', seq + 1));
  for (const std::string& line : lines)
    p.push_back(padded(line, kParameterColumns) + ' ' + rightJustified(integer(seq), kNumberColumns) +
                sectionTag('P', static_cast<int>(p.size()) + 1));
}

void appendTextRecords(std::vector<std::string>& out, const std::vector<std::string>& lines, char section) {
  for (const std::string& line : lines)
    out.push_back(padded(line, kTextColumns) + sectionTag(section, static_cast<int>(out.size()) + 1));
}

std::string terminateRecord(std::size_t s, std::size_t g, std::size_t d, std::size_t p) {
  const std::pair<char, std::size_t> counts[] = {{'S', s}, {'G', g}, {'D', d}, {'P', p}};
  std::string data;
  for (const auto& [letter, count] : counts)
    data += letter + rightJustified(integer(static_cast<long long>(count)), kNumberColumns);
  return padded(data, kTextColumns) + sectionTag('T', 1);
}

}  // namespace

std::string igesText(const std::vector<SketchCurve>& curves, const std::vector<SplineSurface>& surfaces,
                     const IgesOptions& options) {
  const double scale = options.unitsScale;
  if (!std::isfinite(scale) || scale <= 0) throw InputError("the IGES units scale must be a positive number");
  if (curves.empty() && surfaces.empty()) throw InputError("there are no curves or surfaces to export to IGES");
  std::vector<Entity> entities;
  for (std::size_t i = 0; i < curves.size(); ++i)
    entities.push_back(curveEntity(curves[i], static_cast<int>(i), scale));
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    entities.push_back(surfaceEntity(surfaces[i], static_cast<int>(i), scale));

  double largest = 0.0;
  for (const Entity& e : entities) largest = std::max(largest, e.largest);

  std::vector<std::string> s, g, d, p;
  appendTextRecords(s, {"Curvework IGES 5.3: " + std::to_string(curves.size()) + " B-spline curve(s), " +
                            std::to_string(surfaces.size()) + " B-spline surface(s)"},
                    'S');
  appendTextRecords(g, packParameters(globalParameters(options, timestampOf(options), largest), kTextColumns), 'G');
  for (const Entity& e : entities) appendEntity(d, p, e);
  std::string text;
  for (const std::vector<std::string>* section : {&s, &g, &d, &p})
    for (const std::string& line : *section) text += line + '\n';
  return text + terminateRecord(s.size(), g.size(), d.size(), p.size()) + '\n';
}

void writeIges(const std::string& path, const std::vector<SketchCurve>& curves,
               const std::vector<SplineSurface>& surfaces, const IgesOptions& options) {
  IgesOptions named = options;
  if (named.fileName.empty()) named.fileName = std::filesystem::path(path).filename().string();
  writeFileAtomically(path, igesText(curves, surfaces, named));
}

}  // namespace cw::core
