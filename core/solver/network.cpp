#include "core/solver/network.h"

#include "core/util/input_error.h"

#include <cmath>
#include <string>

namespace cw::core {
namespace {

std::string num(double v) { return std::to_string(v); }

void checkStiffness(double v, const char* name) {
  if (!std::isfinite(v) || v < 0)
    throw InputError(std::string("stiffness ") + name + " must be a finite number >= 0 (got " + num(v) + ")");
}

void checkT(const EmbeddedCurve& c, double t, const std::string& what) {
  if (!std::isfinite(t) || t < 0 || t > c.rest.length)
    throw InputError(what + ": curve parameter " + num(t) + " is outside [0, " + num(c.rest.length) +
                     "] (the curve's rest length)");
}

}  // namespace

void validateNetworkParameters(const NetworkParameters& p) {
  const Stiffness& s = p.stiffness;
  checkStiffness(s.intersection, "mu_i (intersection)");
  checkStiffness(s.contact, "mu_c (contact)");
  checkStiffness(s.pull, "mu_p (pull)");
  checkStiffness(s.tangent, "mu_t (tangent)");
  checkStiffness(s.bending, "mu_bend");
  checkStiffness(s.stretching, "mu_stretch");
  checkStiffness(s.scale, "mu_scale");
  if (!std::isfinite(p.rodRadius) || p.rodRadius <= 0)
    throw InputError("rod radius must be a positive finite number (got " + num(p.rodRadius) + ")");
  if (!std::isfinite(p.dMax) || p.dMax <= p.dMin())
    throw InputError("barrier distance d_max must be finite and above d_min = " + num(p.dMin()) + " (got " +
                     num(p.dMax) + ")");
  if (!std::isfinite(p.connectionClearance) || p.connectionClearance < 0)
    throw InputError("connection clearance must be a finite number >= 0");
}

Network::Network(int faceCount) : faceCount_(faceCount) {
  if (faceCount < 0) throw InputError("a network's surface cannot have a negative number of faces");
}

void Network::setParameters(const NetworkParameters& p) {
  validateNetworkParameters(p);
  parameters_ = p;
}

void Network::checkSurfacePoint(const SurfacePoint& p, const std::string& what) const {
  if (p.face < 0 || p.face >= faceCount_)
    throw InputError(what + ": face " + std::to_string(p.face) + " is not a face of the surface (0.." +
                     std::to_string(faceCount_ - 1) + ")");
  constexpr double tol = 1e-12;
  if (!std::isfinite(p.u) || !std::isfinite(p.v) || p.u < -tol || p.v < -tol || p.u + p.v > 1 + tol)
    throw InputError(what + ": (u, v) = (" + num(p.u) + ", " + num(p.v) + ") is outside triangle " +
                     std::to_string(p.face));
}

void Network::checkCurveIndex(int curve, const std::string& what) const {
  if (curve < 0 || curve >= curveCount())
    throw InputError(what + ": no curve " + std::to_string(curve) + " (the network has " +
                     std::to_string(curveCount()) + ")");
}

const EmbeddedCurve& Network::curve(int i) const {
  checkCurveIndex(i, "curve");
  return curves_[i];
}

int Network::addCurve(EmbeddedCurve c) {
  const std::string what = "curve " + std::to_string(curveCount());
  const int n = c.rest.vertexCount();
  if (n < 3) throw InputError(what + ": a curve needs at least 3 vertices (got " + std::to_string(n) + ")");
  if (c.rest.edgeCount() != (c.rest.closed ? n : n - 1) || static_cast<int>(c.rest.arcLength.size()) != n)
    throw InputError(what + ": inconsistent rest state");
  for (int e = 0; e < c.rest.edgeCount(); ++e)
    if (!std::isfinite(c.rest.edgeLengths[e]) || c.rest.edgeLengths[e] <= 0)
      throw InputError(what + ": rest edge " + std::to_string(e) + " has zero or invalid length");
  for (double k : c.rest.curvatures)
    if (!std::isfinite(k)) throw InputError(what + ": non-finite rest curvature");
  if (static_cast<int>(c.points.size()) != n)
    throw InputError(what + ": " + std::to_string(c.points.size()) + " surface points for " + std::to_string(n) +
                     " rest vertices");
  for (int i = 0; i < n; ++i) checkSurfacePoint(c.points[i], what + " vertex " + std::to_string(i));
  if (!std::isfinite(c.scale) || c.scale <= 0)
    throw InputError(what + ": scale must be a positive finite number (got " + num(c.scale) + ")");
  if (c.targetScale && (!std::isfinite(*c.targetScale) || *c.targetScale <= 0))
    throw InputError(what + ": target scale must be a positive finite number");
  curves_.push_back(std::move(c));
  return curveCount() - 1;
}

void Network::removeCurve(int curve) {
  checkCurveIndex(curve, "remove curve");
  auto shift = [curve](int& i) { i = i > curve ? i - 1 : i; };
  std::vector<Connection> cs;
  for (Connection c : connections_)
    if (c.curveA != curve && c.curveB != curve) {
      shift(c.curveA);
      shift(c.curveB);
      cs.push_back(c);
    }
  std::vector<Pin> ps;
  for (Pin p : pins_)
    if (p.curve != curve) {
      shift(p.curve);
      ps.push_back(p);
    }
  std::vector<Pull> pl;
  for (Pull p : pulls_)
    if (p.curve != curve) {
      shift(p.curve);
      pl.push_back(p);
    }
  std::set<int> lk;
  for (int l : locked_)
    if (l != curve) lk.insert(l > curve ? l - 1 : l);
  curves_.erase(curves_.begin() + curve);
  connections_ = std::move(cs);
  pins_ = std::move(ps);
  pulls_ = std::move(pl);
  locked_ = std::move(lk);
}

void Network::setCurveState(int curve, const std::vector<SurfacePoint>& points, double scale) {
  checkCurveIndex(curve, "set curve state");
  const std::string what = "curve " + std::to_string(curve);
  EmbeddedCurve& c = curves_[curve];
  if (points.size() != c.points.size())
    throw InputError(what + ": " + std::to_string(points.size()) + " points for " + std::to_string(c.points.size()) +
                     " vertices");
  for (std::size_t i = 0; i < points.size(); ++i) checkSurfacePoint(points[i], what + " vertex " + std::to_string(i));
  if (!std::isfinite(scale) || scale <= 0) throw InputError(what + ": scale must be a positive finite number");
  for (const Pin& p : pins_)
    if (p.curve == curve && !(points[p.vertex] == p.at))
      throw InputError(what + ": vertex " + std::to_string(p.vertex) + " is pinned and cannot move");
  c.points = points;
  c.scale = scale;
}

void Network::setTargetScale(int curve, std::optional<double> target) {
  checkCurveIndex(curve, "set target scale");
  if (target && (!std::isfinite(*target) || *target <= 0))
    throw InputError("target scale must be a positive finite number (got " + num(*target) + ")");
  curves_[curve].targetScale = target;
}

void Network::checkConnection(const Connection& c) const {
  checkCurveIndex(c.curveA, "connection");
  checkCurveIndex(c.curveB, "connection");
  if (c.curveA == c.curveB) throw InputError("a connection joins two different curves");
  checkT(curves_[c.curveA], c.tA, "connection on curve " + std::to_string(c.curveA));
  checkT(curves_[c.curveB], c.tB, "connection on curve " + std::to_string(c.curveB));
  if (c.angle && (!std::isfinite(*c.angle) || *c.angle < 0 || *c.angle > M_PI))
    throw InputError("connection angle must be in [0, pi] radians");
}

int Network::addConnection(const Connection& c) {
  checkConnection(c);
  connections_.push_back(c);
  return static_cast<int>(connections_.size()) - 1;
}

void Network::setConnection(int index, const Connection& c) {
  if (index < 0 || index >= static_cast<int>(connections_.size()))
    throw InputError("no connection " + std::to_string(index));
  checkConnection(c);
  connections_[index] = c;
}

void Network::removeConnection(int index) {
  if (index < 0 || index >= static_cast<int>(connections_.size()))
    throw InputError("no connection " + std::to_string(index));
  connections_.erase(connections_.begin() + index);
}

int Network::addPin(const Pin& pin) {
  checkCurveIndex(pin.curve, "pin");
  const EmbeddedCurve& c = curves_[pin.curve];
  if (pin.vertex < 0 || pin.vertex >= c.rest.vertexCount())
    throw InputError("pin: curve " + std::to_string(pin.curve) + " has no vertex " + std::to_string(pin.vertex));
  checkSurfacePoint(pin.at, "pin");
  if (isPinned(pin.curve, pin.vertex))
    throw InputError("pin: vertex " + std::to_string(pin.vertex) + " of curve " + std::to_string(pin.curve) +
                     " is already pinned");
  pins_.push_back(pin);
  curves_[pin.curve].points[pin.vertex] = pin.at;
  return static_cast<int>(pins_.size()) - 1;
}

void Network::removePin(int index) {
  if (index < 0 || index >= static_cast<int>(pins_.size())) throw InputError("no pin " + std::to_string(index));
  pins_.erase(pins_.begin() + index);
}

bool Network::isPinned(int curve, int vertex) const {
  for (const Pin& p : pins_)
    if (p.curve == curve && p.vertex == vertex) return true;
  return false;
}

void Network::checkPull(const Pull& p) const {
  checkCurveIndex(p.curve, "pull");
  checkT(curves_[p.curve], p.t, "pull on curve " + std::to_string(p.curve));
  if (!p.target.allFinite()) throw InputError("pull target must be a finite point");
}

void Network::setPulls(const std::vector<Pull>& pulls) {
  for (const Pull& p : pulls) checkPull(p);
  pulls_ = pulls;
}

void Network::setLocked(int curve, bool locked) {
  checkCurveIndex(curve, "lock");
  if (locked)
    locked_.insert(curve);
  else
    locked_.erase(curve);
}

}  // namespace cw::core
