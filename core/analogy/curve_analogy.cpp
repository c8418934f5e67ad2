#include "core/analogy/curve_analogy.h"

#include "core/util/input_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace cw::core {
namespace {

/** The neighbourhood's Gaussian in the index offset has this share of w as its deviation. */
constexpr double kGaussianShare = 0.5;
/** Samples copied from the best match at the start, before B' has a past to compare. */
constexpr int kStartRun = 3;
/** Samples a curve may have after resampling: beyond, the spacing is refused as too small. */
constexpr double kMaxSamples = 1e6;
/** Coherence wins within this much of the best distance too (distances are in units of h^2). */
constexpr double kCoherenceFloor = 1e-6;

/** A polyline with unit tangents and left normals at its samples. */
struct Framed {
  Polyline2 p;
  std::vector<Eigen::Vector2d> t, n;
};

Framed framed(Polyline2 p) {
  Framed f;
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d d = p[std::min(i + 1, m - 1)] - p[i == 0 ? 0 : i - 1];
    const Eigen::Vector2d t = d.norm() > 0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
    f.t.push_back(t);
    f.n.emplace_back(-t.y(), t.x());
  }
  f.p = std::move(p);
  return f;
}

std::vector<double> cumulativeLength(const Polyline2& line) {
  std::vector<double> s{0};
  for (std::size_t i = 1; i < line.size(); ++i) s.push_back(s.back() + (line[i] - line[i - 1]).norm());
  return s;
}

/** A and A' sampled at the same parameters: A's arc length at spacing h. */
void resampleExample(const Polyline2& a, const Polyline2& aPrime, double h, Polyline2& outA, Polyline2& outAPrime) {
  const std::vector<double> s = cumulativeLength(a);
  if (!(s.back() / h <= kMaxSamples))
    throw InputError("a sample spacing of " + std::to_string(h) + " gives a curve of length " + std::to_string(s.back()) +
                     " more than " + std::to_string(kMaxSamples) + " samples");
  const int count = std::max(2, static_cast<int>(std::lround(s.back() / h)) + 1);
  std::size_t k = 0;
  for (int i = 0; i < count; ++i) {
    const double at = s.back() * i / (count - 1);
    while (k + 2 < s.size() && s[k + 1] < at) ++k;
    const double len = s[k + 1] - s[k], f = len > 0 ? std::clamp((at - s[k]) / len, 0.0, 1.0) : 0.0;
    outA.push_back((1 - f) * a[k] + f * a[k + 1]);
    outAPrime.push_back((1 - f) * aPrime[k] + f * aPrime[k + 1]);
  }
}

void checkLine(const Polyline2& line, const char* name) {
  if (line.size() < 2) throw InputError(std::string("curve ") + name + " needs at least two points");
  for (const Eigen::Vector2d& p : line)
    if (!p.allFinite()) throw InputError(std::string("curve ") + name + " has a point that is not finite");
  if (cumulativeLength(line).back() <= 0) throw InputError(std::string("curve ") + name + " has no length");
}

struct Match {
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Rotation2Dd rotation{0.0};
};

class Matcher {
public:
  /** `side`: +1 when the example's changes lie on its left, -1 when on its right. */
  Matcher(const Framed& a, const Polyline2& aPrime, const Framed& b, const AnalogyOptions& o, double h, double side)
      : a_(a), aPrime_(aPrime), b_(b), o_(o), h2_(h * h), side_(side) {
    const double sigma = kGaussianShare * o.halfWidth;
    for (int k = -o.halfWidth; k <= o.halfWidth; ++k) weight_.push_back(std::exp(-k * k / (2 * sigma * sigma)));
  }

  /** Neighbourhood i of B (and the first `built` samples of B') against neighbourhood j of A. */
  Match compare(int i, int j, const Polyline2& bPrime, int built) const {
    // The scratch lists keep their capacity from call to call: this runs for every candidate.
    std::vector<Eigen::Vector2d>& p = p_;
    std::vector<Eigen::Vector2d>& q = q_;
    std::vector<double>& w = w_;
    p.clear();
    q.clear();
    w.clear();
    const int na = static_cast<int>(a_.p.size()), nb = static_cast<int>(b_.p.size()), hw = o_.halfWidth;
    for (int k = -hw; k <= hw; ++k) {
      if (i + k < 0 || i + k >= nb || j + k < 0 || j + k >= na) continue;
      p.push_back(a_.p[static_cast<std::size_t>(j + k)]);
      q.push_back(b_.p[static_cast<std::size_t>(i + k)]);
      w.push_back(weight_[static_cast<std::size_t>(k + hw)]);
      if (k < 0 && i + k < built) {  // what B' already is, against what A' was
        p.push_back(aPrime_[static_cast<std::size_t>(j + k)]);
        q.push_back(bPrime[static_cast<std::size_t>(i + k)]);
        w.push_back(weight_[static_cast<std::size_t>(k + hw)]);
      }
    }
    return aligned(p, q, w, i, j);
  }

private:
  /** The best rotation of p onto q about their weighted centres (closed form), and the cost. */
  Match aligned(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& q, const std::vector<double>& w,
                int i, int j) const {
    Eigen::Vector2d cp = Eigen::Vector2d::Zero(), cq = Eigen::Vector2d::Zero();
    double total = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      cp += w[k] * p[k];
      cq += w[k] * q[k];
      total += w[k];
    }
    cp /= total;
    cq /= total;
    double dot = 0, cross = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Eigen::Vector2d u = p[k] - cp, v = q[k] - cq;
      dot += w[k] * u.dot(v);
      cross += w[k] * (u.x() * v.y() - u.y() * v.x());
    }
    Match m;
    m.rotation = Eigen::Rotation2Dd(std::atan2(cross, dot));
    const Eigen::Matrix2d r = m.rotation.toRotationMatrix();
    if (o_.keepNormalSide && side_ * (r * a_.n[static_cast<std::size_t>(j)]).dot(b_.n[static_cast<std::size_t>(i)]) <= 0)
      return m;
    double d = 0;
    for (std::size_t k = 0; k < p.size(); ++k) d += w[k] * (r * (p[k] - cp) - (q[k] - cq)).squaredNorm() / h2_;
    d += o_.tangentWeight * (r * a_.t[static_cast<std::size_t>(j)] - b_.t[static_cast<std::size_t>(i)]).squaredNorm();
    m.distance = d;
    return m;
  }

  const Framed& a_;
  const Polyline2& aPrime_;
  const Framed& b_;
  const AnalogyOptions& o_;
  double h2_, side_;
  std::vector<double> weight_;
  mutable std::vector<Eigen::Vector2d> p_, q_;
  mutable std::vector<double> w_;
};

/** An example pair as matched: A framed, A', and which side of A its changes lie on. */
struct Example {
  Framed a;
  Polyline2 aPrime;
  double side = 1;
};

/** Which side of A its changes lie on: +1 for its left (where its normals point), -1 for its right. */
double changeSide(const Framed& a, const Polyline2& aPrime) {
  double along = 0;
  for (std::size_t j = 0; j < a.p.size(); ++j) along += (aPrime[j] - a.p[j]).dot(a.n[j]);
  return along < 0 ? -1.0 : 1.0;
}

Polyline2 mirrored(const Polyline2& line) {
  Polyline2 out;
  for (const Eigen::Vector2d& p : line) out.emplace_back(p.x(), -p.y());
  return out;
}

/** Steps 4 and 5: B' sample by sample, each from the best (or the coherent) example sample.
 *  Candidates are numbered example by example: id = e * na + j. */
void synthesize(const std::vector<Example>& examples, const Framed& b, const AnalogyOptions& o, double h, AnalogyResult& r) {
  std::vector<Matcher> matchers;
  for (const Example& ex : examples) matchers.emplace_back(ex.a, ex.aPrime, b, o, h, ex.side);
  const int na = static_cast<int>(examples.front().a.p.size()), nb = static_cast<int>(b.p.size());
  r.filtered.assign(static_cast<std::size_t>(nb), Eigen::Vector2d::Zero());
  r.source.assign(static_cast<std::size_t>(nb), 0);
  const auto valid = [&](int j) { return j >= o.halfWidth && j + o.halfWidth < na; };  // a whole neighbourhood
  const auto place = [&](int i, int id, const Eigen::Rotation2Dd& rot) {
    const Example& ex = examples[static_cast<std::size_t>(id / na)];
    const std::size_t j = static_cast<std::size_t>(id % na);
    r.filtered[static_cast<std::size_t>(i)] = b.p[static_cast<std::size_t>(i)] + rot.toRotationMatrix() * (ex.aPrime[j] - ex.a.p[j]);
    r.source[static_cast<std::size_t>(i)] = id;
  };
  const auto bestFor = [&](int i, int built, int preferred) {
    int best = -1;
    Match bestMatch;
    // Only example samples whose whole neighbourhood exists: a cut-off one has fewer terms and
    // would look closer than it is.
    for (std::size_t e = 0; e < examples.size(); ++e)
      for (int j = o.halfWidth; j + o.halfWidth < na; ++j) {
        const Match m = matchers[e].compare(i, j, r.filtered, built);
        if (m.distance < bestMatch.distance) {
          bestMatch = m;
          best = static_cast<int>(e) * na + j;
        }
      }
    if (preferred >= 0 && valid(preferred % na)) {  // coherence: go on copying where the last sample did
      const Match m = matchers[static_cast<std::size_t>(preferred / na)].compare(i, preferred % na, r.filtered, built);
      // The floor keeps coherence alive where the best match is exact (a straight stretch
      // matches many places at distance 0, and (1 + kappa) times 0 would let none go on).
      if (std::isfinite(m.distance) && m.distance <= (1 + o.kappa) * bestMatch.distance + kCoherenceFloor)
        return std::pair{preferred, m};
    }
    if (best < 0) throw InputError("no part of the example matches B with its normal side kept");
    return std::pair{best, bestMatch};
  };
  // The start: a run of three samples from the best match of B's second sample.
  const auto [start, startMatch] = bestFor(1, 0, -1);
  for (int i = 0; i < std::min(kStartRun, nb); ++i)
    place(i, start / na * na + std::clamp(start % na + i - 1, 0, na - 1), startMatch.rotation);
  for (int i = kStartRun; i < nb; ++i) {
    const int last = r.source[static_cast<std::size_t>(i - 1)];
    const auto [id, m] = bestFor(i, i, last % na + 1 < na ? last + 1 : -1);
    place(i, id, m.rotation);
  }
}

void checkOptions(const AnalogyOptions& o) {
  if (!(o.spacing >= 0) || !std::isfinite(o.spacing)) throw InputError("the sample spacing must be a number >= 0");
  if (o.halfWidth < 1 || o.halfWidth > kMaxHalfWidth)
    throw InputError("the neighbourhood half width must be 1 to " + std::to_string(kMaxHalfWidth));
  if (!(o.kappa >= 0) || !std::isfinite(o.kappa)) throw InputError("kappa must be a number >= 0");
  if (!(o.tangentWeight >= 0) || !std::isfinite(o.tangentWeight)) throw InputError("the tangent weight must be >= 0");
}

}  // namespace

Polyline2 resampleByArcLength(const Polyline2& line, double h) {
  Polyline2 out, unused;
  resampleExample(line, line, h, out, unused);
  return out;
}

double polylineLength(const Polyline2& line) { return cumulativeLength(line).back(); }

double turningEnergy(const Polyline2& line) {
  double e = 0;
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    const Eigen::Vector2d u = line[i] - line[i - 1], v = line[i + 1] - line[i];
    const double angle = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
    e += angle * angle;
  }
  return e;
}

AnalogyResult applyCurveAnalogy(const Polyline2& a, const Polyline2& aPrime, const Polyline2& b, const AnalogyOptions& o) {
  checkOptions(o);
  checkLine(a, "A");
  checkLine(aPrime, "A'");
  checkLine(b, "B");
  if (a.size() != aPrime.size())
    throw InputError("A and A' must have the same number of points (" + std::to_string(a.size()) + " and " +
                     std::to_string(aPrime.size()) + "): A' is A changed point for point");
  const double h = o.spacing > 0 ? o.spacing : cumulativeLength(a).back() / static_cast<double>(a.size() - 1);
  Polyline2 as, aps;
  resampleExample(a, aPrime, h, as, aps);
  const std::size_t least = static_cast<std::size_t>(2 * o.halfWidth + 1);
  AnalogyResult r;
  r.target = resampleByArcLength(b, h);
  Polyline2 normals;
  if (!o.targetNormals.empty()) {
    if (o.targetNormals.size() != b.size())
      throw InputError("B's normals must be one per point of B (" + std::to_string(o.targetNormals.size()) + " for " +
                       std::to_string(b.size()) + ")");
    Polyline2 unused;
    resampleExample(b, o.targetNormals, h, unused, normals);
  }
  if (as.size() < least || r.target.size() < least)
    throw InputError("at spacing " + std::to_string(h) + " the curves need at least " + std::to_string(least) +
                     " samples each (2w + 1); A has " + std::to_string(as.size()) + ", B " + std::to_string(r.target.size()));
  Framed fb = framed(r.target);
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].norm() > 0) fb.n[i] = normals[i].normalized();
  // Keeping the normal side, the example's mirror image is a candidate too: where B's normal
  // side is its right, only the mirror image can bring the bumps there.
  Framed fa = framed(as);
  const double side = changeSide(fa, aps);
  std::vector<Example> examples{{std::move(fa), aps, side}};
  if (o.keepNormalSide) examples.push_back({framed(mirrored(as)), mirrored(aps), -side});
  synthesize(examples, fb, o, h, r);
  return r;
}

}  // namespace cw::core
