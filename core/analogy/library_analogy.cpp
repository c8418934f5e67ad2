#include "core/analogy/library_analogy.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cw::core {
namespace {

/** Samples per spline segment: A and A' sampled at the same parameters, B as densely. */
constexpr int kSamplesPerSegment = 40;
/** Without a spacing, samples lie this share of A's length apart. */
constexpr double kDefaultSpacingShare = 0.01;
/** The shipped examples: a line this long, with this many waves or spikes. */
constexpr double kExampleLength = 4;
constexpr int kExampleFeatures = 8;
constexpr double kWaveAmplitude = 0.08;
/** The smoothing example's waves fade out over this share of its length. */
constexpr double kWaveFadeShare = 0.75;
constexpr double kSpikeHeight = 0.2;
constexpr double kSpikeHalfWidth = 0.1;
/** Control points per feature of the shipped examples. */
constexpr int kPointsPerFeature = 10;
/** Samples of a shipped example curve when it is laid on a surface. */
constexpr int kExampleSamples = 400;

Polyline2 sampledAt(const LibraryCurve& c, int segments) {
  const SplineShape shape(c);
  Polyline2 out;
  const int n = segments * kSamplesPerSegment;
  for (int i = 0; i <= n; ++i) out.push_back(shape.point(shape.segmentCount() * static_cast<double>(i) / n));
  return out;
}

LibraryCurve exampleLine(const std::string& name, double (*height)(double)) {
  LibraryCurve c;
  c.name = name;
  c.spline = SplineType::CatmullRom;
  const int n = kExampleFeatures * kPointsPerFeature;
  for (int i = 0; i <= n; ++i) {
    const double x = kExampleLength * i / n;
    c.controlPoints.emplace_back(x, height ? height(x) : 0.0);
  }
  c.sampleCount = kExampleSamples;
  return c;
}

/** Waves that fade out along the line, and a straight end: a surface that is nearly smooth
 *  already then finds its match where A is nearly straight too, and keeps its shape. */
double wave(double x) {
  const double fade = std::clamp(1 - x / (kWaveFadeShare * kExampleLength), 0.0, 1.0);
  return kWaveAmplitude * fade * std::sin(2 * std::numbers::pi * kExampleFeatures * x / kExampleLength);
}

double spike(double x) {
  const double period = kExampleLength / kExampleFeatures;
  const double phase = std::fmod(x, period) / period;  // a spike in the middle of each period
  return kSpikeHeight * std::max(0.0, 1 - std::abs(phase - 0.5) * period / kSpikeHalfWidth);
}

}  // namespace

std::pair<Polyline2, Polyline2> examplePolylines(const LibraryCurve& a, const LibraryCurve& aPrime) {
  if (a.controlPoints.size() != aPrime.controlPoints.size())
    throw InputError("A and A' must have as many control points (" + std::to_string(a.controlPoints.size()) + " and " +
                     std::to_string(aPrime.controlPoints.size()) + "): A' is A changed");
  if (a.closed != aPrime.closed) throw InputError("A and A' must both be open or both closed");
  if (!a.isComplete()) throw InputError("the example curve A has too few control points");
  const int segments = SplineShape(a).segmentCount();
  return {sampledAt(a, segments), sampledAt(aPrime, segments)};
}

Polyline2 analogyTarget(const LibraryCurve& b) {
  if (!b.isComplete()) throw InputError("the curve B has too few control points");
  return sampledAt(b, SplineShape(b).segmentCount());
}

LibraryCurve analogyOfCurve(const LibraryCurve& a, const LibraryCurve& aPrime, const LibraryCurve& b, AnalogyOptions o,
                            AnalogyResult* detail) {
  const auto [pa, pap] = examplePolylines(a, aPrime);
  if (o.spacing <= 0) o.spacing = kDefaultSpacingShare * polylineLength(pa);
  const AnalogyResult r = applyCurveAnalogy(pa, pap, analogyTarget(b), o);
  LibraryCurve result = b;
  result.name = b.name + " analogy";
  result.spline = SplineType::BSpline;  // C2 through the samples: their sample-to-sample jitter does not show in the curvature
  result.controlPoints.clear();
  const std::size_t end = b.closed ? r.filtered.size() - 1 : r.filtered.size();  // a closed curve's last sample is its first
  for (std::size_t i = 0; i < end; ++i) result.controlPoints.push_back(r.filtered[i]);
  result.sampleCount = std::clamp(static_cast<int>(end), kMinSampleCount, kMaxSampleCount);
  if (detail) *detail = r;
  return result;
}

const std::vector<std::string>& analogyExampleNames() {
  static const std::vector<std::string> names{"Smoothing", "Spikes"};
  return names;
}

std::pair<LibraryCurve, LibraryCurve> makeAnalogyExample(const std::string& name) {
  if (name == "Smoothing") return {exampleLine("Smoothing A", wave), exampleLine("Smoothing A'", nullptr)};
  if (name == "Spikes") return {exampleLine("Spikes A", nullptr), exampleLine("Spikes A'", spike)};
  throw InputError("unknown analogy example \"" + name + "\": known are Smoothing, Spikes");
}

}  // namespace cw::core
