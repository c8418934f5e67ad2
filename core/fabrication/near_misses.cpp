#include "core/fabrication/near_misses.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace cw::core {
namespace {

using Eigen::Vector3d;

/** Pieces are at most this fraction of the closest distance that matters, so that a run of
 *  close pairs is connected in the pieces' indices. */
constexpr double kPieceFraction = 0.5;
/** A curve near itself: the two points must be farther apart along it than this many times
 *  the distance that matters (a tight bend is not a near miss). */
constexpr double kSelfArcFactor = M_PI;

struct Piece {
  int curve = -1, index = 0;  // index: position along its curve
  Vector3d a, b;
  double s0 = 0.0, radius = 0.0;
};

struct Candidate {
  int p = -1, q = -1;  // pieces, p < q
  double distance = 0.0, sp = 0.0, sq = 0.0;
  Vector3d xp, xq;
};

/** Closest points of segments (a0, a1) and (b0, b1): parameters s, t in [0, 1] (Ericson,
 *  Real-Time Collision Detection, 5.1.9). */
void closestParameters(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1, double& s,
                       double& t) {
  const Vector3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-30;
  if (a <= kEps && e <= kEps) {
    s = t = 0;
    return;
  }
  if (a <= kEps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kEps) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

std::vector<Piece> cutIntoPieces(const std::vector<SpaceCurve>& curves, double maxLength,
                                 std::vector<int>& firstPiece, std::vector<double>& curveLength) {
  std::vector<Piece> pieces;
  for (int c = 0; c < static_cast<int>(curves.size()); ++c) {
    firstPiece.push_back(static_cast<int>(pieces.size()));
    const auto& p = curves[c].points;
    const std::size_t segments = p.size() < 2 ? p.size() : (curves[c].closed ? p.size() : p.size() - 1);
    double s = 0.0;
    int index = 0;
    for (std::size_t i = 0; i < segments; ++i) {
      const Vector3d a = p[i], b = p.size() < 2 ? p[i] : p[(i + 1) % p.size()];
      const double len = (b - a).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / maxLength)));
      for (int k = 0; k < n; ++k)
        pieces.push_back({c, index++, a + (b - a) * k / n, a + (b - a) * (k + 1) / n, s + len * k / n, curves[c].radius});
      s += len;
    }
    curveLength.push_back(s);
  }
  firstPiece.push_back(static_cast<int>(pieces.size()));
  return pieces;
}

/** Close pairs of pieces, through a uniform grid of the pieces' midpoints. */
std::vector<Candidate> closePairs(const std::vector<Piece>& pieces, const std::vector<SpaceCurve>& curves,
                                  const std::vector<double>& curveLength, double gap, double cell) {
  auto key = [cell](const Vector3d& x) {
    const Eigen::Vector3i k = (x / cell).array().floor().cast<int>();
    return std::tuple<int, int, int>(k.x(), k.y(), k.z());
  };
  std::map<std::tuple<int, int, int>, std::vector<int>> grid;
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i) grid[key(0.5 * (pieces[i].a + pieces[i].b))].push_back(i);
  std::vector<Candidate> out;
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
    const Piece& p = pieces[i];
    const auto [kx, ky, kz] = key(0.5 * (p.a + p.b));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({kx + dx, ky + dy, kz + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            const Piece& q = pieces[j];
            const double limit = p.radius + q.radius + gap;
            if (p.curve == q.curve) {
              const double along = std::abs(q.s0 - p.s0);
              const double apart = curves[p.curve].closed ? std::min(along, curveLength[p.curve] - along) : along;
              if (apart <= kSelfArcFactor * limit) continue;
            }
            double s = 0, t = 0;
            closestParameters(p.a, p.b, q.a, q.b, s, t);
            const Vector3d xp = p.a + s * (p.b - p.a), xq = q.a + t * (q.b - q.a);
            const double d = (xp - xq).norm();
            if (d >= limit) continue;
            out.push_back({i, j, d, p.s0 + s * (p.b - p.a).norm(), q.s0 + t * (q.b - q.a).norm(), xp, xq});
          }
        }
  }
  return out;
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/** Groups candidates whose pieces are neighbours along both curves (a run of close pairs). */
std::vector<int> runsOf(const std::vector<Candidate>& cand, const std::vector<Piece>& pieces,
                        const std::vector<SpaceCurve>& curves, const std::vector<int>& firstPiece) {
  std::map<std::pair<int, int>, int> at;
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) at[{cand[i].p, cand[i].q}] = i;
  auto step = [&](int piece, int d) {
    const int c = pieces[piece].curve, first = firstPiece[c], count = firstPiece[c + 1] - first;
    const int k = pieces[piece].index + d;
    if (curves[c].closed) return first + (k % count + count) % count;
    return k < 0 || k >= count ? -1 : first + k;
  };
  std::vector<int> parent(cand.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < static_cast<int>(cand.size()); ++i)
    for (int dp = -1; dp <= 1; ++dp)
      for (int dq = -1; dq <= 1; ++dq) {
        const int p = step(cand[i].p, dp), q = step(cand[i].q, dq);
        if (p < 0 || q < 0) continue;
        const auto it = at.find({std::min(p, q), std::max(p, q)});
        if (it != at.end()) parent[findRoot(parent, i)] = findRoot(parent, it->second);
      }
  std::vector<int> run(cand.size());
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) run[i] = findRoot(parent, i);
  return run;
}

bool touchesJoint(const Candidate& c, const std::vector<Piece>& pieces, const std::vector<CurveJoint>& joints) {
  const int ca = pieces[c.p].curve, cb = pieces[c.q].curve;
  const double reach = pieces[c.p].radius + pieces[c.q].radius;
  for (const CurveJoint& j : joints) {
    if (j.curveA == ca && j.curveB == cb && ((c.xp - j.a).norm() < reach || (c.xq - j.b).norm() < reach)) return true;
    if (j.curveA == cb && j.curveB == ca && ((c.xp - j.b).norm() < reach || (c.xq - j.a).norm() < reach)) return true;
  }
  return false;
}

}  // namespace

std::vector<NearMiss> findNearMisses(const std::vector<SpaceCurve>& curves, const std::vector<CurveJoint>& joints,
                                     double gapMm) {
  if (curves.empty()) return {};
  double rMin = curves.front().radius, rMax = rMin;
  for (const SpaceCurve& c : curves) rMin = std::min(rMin, c.radius), rMax = std::max(rMax, c.radius);
  const double maxPiece = kPieceFraction * (2 * rMin + gapMm);
  std::vector<int> firstPiece;
  std::vector<double> curveLength;
  const std::vector<Piece> pieces = cutIntoPieces(curves, maxPiece, firstPiece, curveLength);
  const std::vector<Candidate> cand = closePairs(pieces, curves, curveLength, gapMm, 2 * rMax + gapMm + maxPiece);
  const std::vector<int> run = runsOf(cand, pieces, curves, firstPiece);

  std::map<int, int> best;  // run -> closest candidate
  std::map<int, bool> joint;
  for (int i = 0; i < static_cast<int>(cand.size()); ++i) {
    auto [it, fresh] = best.try_emplace(run[i], i);
    if (!fresh && cand[i].distance < cand[it->second].distance) it->second = i;
    joint[run[i]] = joint[run[i]] || touchesJoint(cand[i], pieces, joints);
  }
  std::vector<NearMiss> out;
  for (const auto& [r, i] : best) {
    if (joint[r]) continue;
    const Candidate& c = cand[i];
    NearMiss m{pieces[c.p].curve, pieces[c.q].curve, c.sp, c.sq, c.xp, c.xq, c.distance,
               c.distance - pieces[c.p].radius - pieces[c.q].radius};
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const NearMiss& a, const NearMiss& b) {
    return std::tie(a.gap, a.curveA, a.curveB, a.tA) < std::tie(b.gap, b.curveA, b.curveB, b.tA);
  });
  return out;
}

}  // namespace cw::core
