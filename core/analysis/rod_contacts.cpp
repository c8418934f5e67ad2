#include "core/analysis/rod_contacts.h"

#include "core/util/closest_segments.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace cw::core {
namespace {

struct Segment {
  int curve, index;  // index within its curve
  Eigen::Vector3d p, q;
  double t0;         // arc length at p
};

struct Pair {
  int si, sj;  // global segment indices, si < sj
  double ta, tb, distance;
  Eigen::Vector3d pa, pb;
};

std::uint64_t key(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

struct Grid {
  double cell;
  std::unordered_map<std::uint64_t, std::vector<int>> cells;
  static std::uint64_t cellKey(long x, long y, long z) {
    // 21 bits per axis; collisions only merge buckets, the distance test stays exact.
    return (std::uint64_t(x & 0x1fffff) << 42) | (std::uint64_t(y & 0x1fffff) << 21) | std::uint64_t(z & 0x1fffff);
  }
};

class UnionFind {
public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) { return parent_[i] == i ? i : parent_[i] = find(parent_[i]); }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

private:
  std::vector<int> parent_;
};

/** The network's segments, and what the phases below share. */
struct Segments {
  const RodNetworkInput& input;
  std::vector<Segment> segs;
  std::vector<int> firstSeg;    ///< per curve
  std::vector<double> lengths;  ///< per curve
  double total = 0.0;

  explicit Segments(const RodNetworkInput& in) : input(in), firstSeg(in.curves.size()), lengths(in.curves.size()) {
    for (std::size_t c = 0; c < in.curves.size(); ++c) {
      const Polyline3& pl = in.curves[c];
      const int n = static_cast<int>(pl.points.size()), m = pl.closed ? n : n - 1;
      firstSeg[c] = static_cast<int>(segs.size());
      double t = 0.0;
      for (int e = 0; e < m; ++e) {
        segs.push_back({static_cast<int>(c), e, pl.points[e], pl.points[(e + 1) % n], t});
        t += (pl.points[(e + 1) % n] - pl.points[e]).norm();
      }
      lengths[c] = t;
      total += t;
    }
  }
  int count(int c) const {
    return static_cast<int>(input.curves[c].closed ? input.curves[c].points.size() : input.curves[c].points.size() - 1);
  }
  /** The segment `delta` along from segment s on its curve (wrapping when closed), or -1. */
  int neighbour(int s, int delta) const {
    const Segment& S = segs[s];
    const int m = count(S.curve);
    int j = S.index + delta;
    if (input.curves[S.curve].closed) j = (j + m) % m;
    else if (j < 0 || j >= m) return -1;
    return firstSeg[S.curve] + j;
  }
  /** The segment a site lies on. */
  int at(const RodSite& site) const {
    const Polyline3& pl = input.curves[site.curve];
    const int n = static_cast<int>(pl.points.size());
    double t = 0.0;
    for (int e = 0; e < count(site.curve); ++e) {
      t += (pl.points[(e + 1) % n] - pl.points[e]).norm();
      if (site.t <= t) return firstSeg[site.curve] + e;
    }
    return firstSeg[site.curve] + count(site.curve) - 1;
  }
};

/** Pairs of segments closer than d (a curve and itself only when minSelf apart along it),
 *  through a grid: each segment goes into every cell its box, grown by d / 2, touches. */
std::vector<Pair> closePairs(const Segments& g, double d, double minSelf) {
  Grid grid{std::max(d, g.total / static_cast<double>(g.segs.size())), {}};
  for (int s = 0; s < static_cast<int>(g.segs.size()); ++s) {
    const Eigen::Vector3d lo = g.segs[s].p.cwiseMin(g.segs[s].q).array() - 0.5 * d;
    const Eigen::Vector3d hi = g.segs[s].p.cwiseMax(g.segs[s].q).array() + 0.5 * d;
    const Eigen::Vector3d a = lo / grid.cell, b = hi / grid.cell;
    for (long x = std::lround(std::floor(a.x())); x <= std::lround(std::floor(b.x())); ++x)
      for (long y = std::lround(std::floor(a.y())); y <= std::lround(std::floor(b.y())); ++y)
        for (long z = std::lround(std::floor(a.z())); z <= std::lround(std::floor(b.z())); ++z)
          grid.cells[Grid::cellKey(x, y, z)].push_back(s);
  }
  std::unordered_set<std::uint64_t> seen;
  std::vector<Pair> pairs;
  for (const auto& [k, list] : grid.cells)
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = i + 1; j < list.size(); ++j) {
        const int si = std::min(list[i], list[j]), sj = std::max(list[i], list[j]);
        if (si == sj || !seen.insert(key(si, sj)).second) continue;
        const Segment &A = g.segs[si], &B = g.segs[sj];
        double s, t;
        closestSegmentParameters(A.p, A.q, B.p, B.q, s, t);
        const Eigen::Vector3d pa = A.p + s * (A.q - A.p), pb = B.p + t * (B.q - B.p);
        const double dist = (pa - pb).norm();
        if (dist > d) continue;
        const double ta = A.t0 + s * (A.q - A.p).norm(), tb = B.t0 + t * (B.q - B.p).norm();
        if (A.curve == B.curve) {
          double arc = std::abs(tb - ta);
          if (g.input.curves[A.curve].closed) arc = std::min(arc, g.lengths[A.curve] - arc);
          if (arc < minSelf) continue;
        }
        pairs.push_back({si, sj, ta, tb, dist, pa, pb});
      }
  return pairs;
}

/** Runs of close pairs: neighbours in both segment indices. */
std::unordered_map<int, std::vector<int>> runsOf(const Segments& g, const std::vector<Pair>& pairs) {
  std::unordered_map<std::uint64_t, int> byKey;
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) byKey[key(pairs[i].si, pairs[i].sj)] = i;
  UnionFind runs(static_cast<int>(pairs.size()));
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i)
    for (int da = -1; da <= 1; ++da)
      for (int db = -1; db <= 1; ++db) {
        const int a = g.neighbour(pairs[i].si, da), b = g.neighbour(pairs[i].sj, db);
        if (a < 0 || b < 0) continue;
        const auto it = byKey.find(key(std::min(a, b), std::max(a, b)));
        if (it != byKey.end()) runs.unite(i, it->second);
      }
  std::unordered_map<int, std::vector<int>> groups;
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) groups[runs.find(i)].push_back(i);
  return groups;
}

/** Whether a run passes through an explicit junction: one of its members next to the run on
 *  each side (one member near both ends also counts: a self-contact at one junction). */
bool joined(const Segments& g, const std::vector<Pair>& pairs, const std::vector<int>& run,
            const std::vector<std::vector<int>>& junctionSegs) {
  std::unordered_set<int> sa, sb;
  for (int i : run)
    for (int delta = -1; delta <= 1; ++delta) {
      if (int a = g.neighbour(pairs[i].si, delta); a >= 0) sa.insert(a);
      if (int b = g.neighbour(pairs[i].sj, delta); b >= 0) sb.insert(b);
    }
  for (const auto& js : junctionSegs) {
    bool hasA = false, hasB = false;
    for (int s : js) {
      hasA = hasA || sa.count(s);
      hasB = hasB || sb.count(s);
    }
    if (hasA && hasB) return true;
  }
  return false;
}

/** A run's contacts: its closest pair in each window of `spacing` arc length on the first curve
 *  (unwrapped when the run crosses the seam of a closed curve, so a window is not split there). */
void contactsOfRun(const Segments& g, const std::vector<Pair>& pairs, std::vector<int>& run, double spacing,
                   std::vector<RodContact>& out) {
  const int ca = g.segs[pairs[run.front()].si].curve;
  const double len = g.lengths[ca];
  std::vector<double> along(pairs.size());
  double lo = len, hi = 0.0;
  for (int p : run) {
    lo = std::min(lo, pairs[p].ta);
    hi = std::max(hi, pairs[p].ta);
  }
  const bool wraps = g.input.curves[ca].closed && hi - lo > 0.5 * len;
  for (int p : run) along[p] = wraps && pairs[p].ta < 0.5 * len ? pairs[p].ta + len : pairs[p].ta;
  std::sort(run.begin(), run.end(), [&](int x, int y) { return along[x] < along[y]; });
  std::size_t i = 0;
  while (i < run.size()) {
    const double start = along[run[i]];
    int best = run[i];
    std::size_t j = i;
    for (; j < run.size() && along[run[j]] < start + spacing; ++j)
      if (pairs[run[j]].distance < pairs[best].distance) best = run[j];
    const Pair& p = pairs[best];
    out.push_back({{g.segs[p.si].curve, p.ta}, {g.segs[p.sj].curve, p.tb}, p.distance, 0.5 * (p.pa + p.pb)});
    i = j;
  }
}

}  // namespace

std::vector<RodContact> findContacts(const RodNetworkInput& input, const ContactOptions& options) {
  validateRodInput(input);
  const double d = options.fusingDistance > 0 ? options.fusingDistance : 2.0 * input.rodRadius;
  const double spacing = options.spacing > 0 ? options.spacing : 10.0 * input.rodRadius;
  const double minSelf = options.minSelfArcSeparation > 0 ? options.minSelfArcSeparation : 4.0 * d;
  if (!std::isfinite(d) || !std::isfinite(spacing)) throw InputError("fusing distance and spacing must be finite");
  const Segments g(input);
  const std::vector<Pair> pairs = closePairs(g, d, minSelf);
  auto groups = runsOf(g, pairs);
  std::vector<std::vector<int>> junctionSegs;
  for (const Junction& j : input.junctions) {
    std::vector<int> s;
    for (const RodSite& m : j.members) s.push_back(g.at(m));
    junctionSegs.push_back(std::move(s));
  }
  std::vector<RodContact> contacts;
  for (auto& [root, run] : groups)
    if (!(options.skipJoined && joined(g, pairs, run, junctionSegs))) contactsOfRun(g, pairs, run, spacing, contacts);
  std::sort(contacts.begin(), contacts.end(), [](const RodContact& x, const RodContact& y) {
    return std::tie(x.a.curve, x.b.curve, x.a.t, x.b.t) < std::tie(y.a.curve, y.b.curve, y.a.t, y.b.t);
  });
  return contacts;
}

std::vector<Junction> contactsToJunctions(const std::vector<RodContact>& contacts) {
  std::vector<Junction> out;
  out.reserve(contacts.size());
  for (const RodContact& c : contacts) out.push_back({{c.a, c.b}});
  return out;
}

}  // namespace cw::core
