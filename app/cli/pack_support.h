#pragma once
// What the packing commands (pack-sphere, pack) share: numeric options and the run's statistics.
#include <QCommandLineParser>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

namespace cw::app::cli {

/** Parses option `o`, if given, as a number (an integer if asked); false and a message on failure. */
inline bool readNumber(const QCommandLineParser& p, const QCommandLineOption& o, double& out, bool integer,
                       std::string& error) {
  if (!p.isSet(o)) return true;
  bool ok = false;
  const double v = integer ? double(p.value(o).toInt(&ok)) : p.value(o).toDouble(&ok);
  if (!ok) {
    error = "--" + o.names().first().toStdString() + " must be " + (integer ? "an integer" : "a number");
    return false;
  }
  out = v;
  return true;
}

/** Mean, median and largest of a run's seconds per iteration (0 for no iterations). */
struct StepTimes {
  double mean = 0, median = 0, max = 0;
  explicit StepTimes(std::vector<double> s) {
    if (s.empty()) return;
    std::sort(s.begin(), s.end());
    const std::size_t k = s.size();
    mean = std::accumulate(s.begin(), s.end(), 0.0) / double(k);
    median = k % 2 ? s[k / 2] : 0.5 * (s[k / 2 - 1] + s[k / 2]);
    max = s.back();
  }
};

/** The statistics both packing commands write (a public interface: see the README), from a
 *  PackSphereResult or a PackSurfaceResult. */
template <class Result>
nlohmann::json packStatistics(const Result& r, int curves) {
  const StepTimes t(r.secondsPerIteration);
  return {
      {"dofs", r.dofs},
      {"curves", curves},
      {"iterations", int(r.secondsPerIteration.size())},
      {"seconds_per_iteration", {{"mean", t.mean}, {"median", t.median}, {"max", t.max}}},
      {"total_seconds", r.totalSeconds},
      {"energy", r.energy},
      {"min_curve_distance", r.minCurveDistance},
      {"d_min", r.dMin},
      {"intersection_cuts", r.intersectionCuts},
  };
}

/** The one-line summary on stdout. */
template <class Result>
void printPackSummary(const char* command, const Result& r, int curves) {
  const StepTimes t(r.secondsPerIteration);
  std::printf("%s: %d curves, %d DOFs, %d iterations, %.4f s per iteration (mean), min distance %.6g (d_min %.6g), "
              "%d cuts, %d rejected steps\n",
              command, curves, r.dofs, int(r.secondsPerIteration.size()), t.mean, r.minCurveDistance, r.dMin,
              r.intersectionCuts, r.rejectedSteps);
}

}  // namespace cw::app::cli
