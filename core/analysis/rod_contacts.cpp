#include "core/analysis/rod_contacts.h"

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

/** Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection, 5.1.9). */
void closestPoints(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                   const Eigen::Vector3d& q2, double& s, double& t) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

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

}  // namespace

std::vector<RodContact> findContacts(const RodNetworkInput& input, const ContactOptions& options) {
  validateRodInput(input);
  const double d = options.fusingDistance > 0 ? options.fusingDistance : 2.0 * input.rodRadius;
  const double spacing = options.spacing > 0 ? options.spacing : 10.0 * input.rodRadius;
  const double minSelf = options.minSelfArcSeparation > 0 ? options.minSelfArcSeparation : 4.0 * d;
  if (!std::isfinite(d) || !std::isfinite(spacing)) throw InputError("fusing distance and spacing must be finite");

  std::vector<Segment> segs;
  std::vector<int> firstSeg(input.curves.size());
  std::vector<double> lengths(input.curves.size());
  double total = 0.0;
  for (std::size_t c = 0; c < input.curves.size(); ++c) {
    const Polyline3& pl = input.curves[c];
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
  const auto segCount = [&](int c) {
    return static_cast<int>(input.curves[c].closed ? input.curves[c].points.size() : input.curves[c].points.size() - 1);
  };

  // Segments go into every grid cell their inflated box touches.
  Grid grid{std::max(d, total / static_cast<double>(segs.size())), {}};
  for (int s = 0; s < static_cast<int>(segs.size()); ++s) {
    const Eigen::Vector3d lo = segs[s].p.cwiseMin(segs[s].q).array() - 0.5 * d;
    const Eigen::Vector3d hi = segs[s].p.cwiseMax(segs[s].q).array() + 0.5 * d;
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
        const Segment &A = segs[si], &B = segs[sj];
        double s, t;
        closestPoints(A.p, A.q, B.p, B.q, s, t);
        const Eigen::Vector3d pa = A.p + s * (A.q - A.p), pb = B.p + t * (B.q - B.p);
        const double dist = (pa - pb).norm();
        if (dist > d) continue;
        const double ta = A.t0 + s * (A.q - A.p).norm(), tb = B.t0 + t * (B.q - B.p).norm();
        if (A.curve == B.curve) {
          double arc = std::abs(tb - ta);
          if (input.curves[A.curve].closed) arc = std::min(arc, lengths[A.curve] - arc);
          if (arc < minSelf) continue;
        }
        pairs.push_back({si, sj, ta, tb, dist, pa, pb});
      }

  // Runs of touching segment pairs: neighbours in both segment indices (wrapping when closed).
  std::unordered_map<std::uint64_t, int> byKey;
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) byKey[key(pairs[i].si, pairs[i].sj)] = i;
  UnionFind runs(static_cast<int>(pairs.size()));
  const auto neighbour = [&](int s, int delta) {
    const Segment& S = segs[s];
    const int m = segCount(S.curve);
    int j = S.index + delta;
    if (input.curves[S.curve].closed) j = (j + m) % m;
    else if (j < 0 || j >= m) return -1;
    return firstSeg[S.curve] + j;
  };
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i)
    for (int da = -1; da <= 1; ++da)
      for (int db = -1; db <= 1; ++db) {
        const int a = neighbour(pairs[i].si, da), b = neighbour(pairs[i].sj, db);
        if (a < 0 || b < 0) continue;
        const auto it = byKey.find(key(std::min(a, b), std::max(a, b)));
        if (it != byKey.end()) runs.unite(i, it->second);
      }
  std::unordered_map<int, std::vector<int>> groups;
  for (int i = 0; i < static_cast<int>(pairs.size()); ++i) groups[runs.find(i)].push_back(i);

  // Segment of a site, for matching runs against explicit junctions.
  const auto segmentAt = [&](const RodSite& site) {
    const Polyline3& pl = input.curves[site.curve];
    const int n = static_cast<int>(pl.points.size());
    double t = 0.0;
    for (int e = 0; e < segCount(site.curve); ++e) {
      t += (pl.points[(e + 1) % n] - pl.points[e]).norm();
      if (site.t <= t) return firstSeg[site.curve] + e;
    }
    return firstSeg[site.curve] + segCount(site.curve) - 1;
  };
  std::vector<std::vector<int>> junctionSegs;
  for (const Junction& j : input.junctions) {
    std::vector<int> s;
    for (const RodSite& m : j.members) s.push_back(segmentAt(m));
    junctionSegs.push_back(std::move(s));
  }
  const auto joined = [&](const std::vector<int>& run) {
    std::unordered_set<int> sa, sb;
    for (int i : run)
      for (int delta = -1; delta <= 1; ++delta) {
        if (int a = neighbour(pairs[i].si, delta); a >= 0) sa.insert(a);
        if (int b = neighbour(pairs[i].sj, delta); b >= 0) sb.insert(b);
      }
    for (const auto& js : junctionSegs) {
      bool hasA = false, hasB = false;
      for (int s : js) {
        hasA = hasA || sa.count(s);
        hasB = hasB || sb.count(s);
      }
      // One member near both ends of the run also counts (a self-contact at one junction).
      if (hasA && hasB) return true;
    }
    return false;
  };

  std::vector<RodContact> contacts;
  for (auto& [root, run] : groups) {
    if (options.skipJoined && joined(run)) continue;
    // Arc length along the run on the first curve, unwrapped when the run crosses the seam of a
    // closed curve (otherwise the windows below would split it there).
    const int ca = segs[pairs[run.front()].si].curve;
    const double len = lengths[ca];
    std::vector<double> along(pairs.size());
    double lo = len, hi = 0.0;
    for (int p : run) {
      lo = std::min(lo, pairs[p].ta);
      hi = std::max(hi, pairs[p].ta);
    }
    const bool wraps = input.curves[ca].closed && hi - lo > 0.5 * len;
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
      contacts.push_back({{segs[p.si].curve, p.ta}, {segs[p.sj].curve, p.tb}, p.distance, 0.5 * (p.pa + p.pb)});
      i = j;
    }
  }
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
