#include "core/analysis/rod_model.h"

#include "core/analysis/rod_contacts.h"
#include "core/analysis/rod_kernels.h"
#include "core/util/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

namespace cw::core {
namespace {

class UnionFind {
public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) { return parent_[i] == i ? i : parent_[i] = find(parent_[i]); }
  void unite(int a, int b) { parent_[find(a)] = find(b); }

private:
  std::vector<int> parent_;
};

/** Arc-length table of one input polyline. */
struct CurveTable {
  const Polyline3* curve = nullptr;
  std::vector<double> s;  // arc length at each point; closed curves get s[n] = length
  double length = 0.0;

  explicit CurveTable(const Polyline3& c) : curve(&c) {
    const int n = static_cast<int>(c.points.size());
    s.push_back(0.0);
    for (int i = 1; i < n; ++i) s.push_back(s.back() + (c.points[i] - c.points[i - 1]).norm());
    if (c.closed) s.push_back(s.back() + (c.points[0] - c.points[n - 1]).norm());
    length = s.back();
  }
  double wrap(double t) const {
    if (!curve->closed) return std::clamp(t, 0.0, length);
    t = std::fmod(t, length);
    return t < 0 ? t + length : t;
  }
  /** Segment index and weight of arc length t. */
  std::pair<int, double> locate(double t) const {
    t = wrap(t);
    const int segs = static_cast<int>(s.size()) - 1;
    const int i = std::clamp(static_cast<int>(std::upper_bound(s.begin(), s.end(), t) - s.begin()) - 1, 0, segs - 1);
    return {i, std::clamp((t - s[i]) / (s[i + 1] - s[i]), 0.0, 1.0)};
  }
  Eigen::Vector3d point(double t) const {
    const auto [i, w] = locate(t);
    const int n = static_cast<int>(curve->points.size());
    return (1.0 - w) * curve->points[i] + w * curve->points[(i + 1) % n];
  }
  Eigen::Vector3d normal(double t) const {
    if (curve->normals.empty()) return Eigen::Vector3d::Zero();
    const auto [i, w] = locate(t);
    const int n = static_cast<int>(curve->points.size());
    return ((1.0 - w) * curve->normals[i] + w * curve->normals[(i + 1) % n]).normalized();
  }
};

/** Node parameters strictly inside (t0, t1): about (t1 - t0) / h equal pieces, each snapped to
 *  an input point when one is near, so down-sampling keeps the polyline's own points. */
std::vector<double> spanNodes(const CurveTable& table, double t0, double t1, double h) {
  const int n = std::max(1, static_cast<int>(std::lround((t1 - t0) / h)));
  const double piece = (t1 - t0) / n;
  std::vector<double> vertexT(table.s.begin(), table.s.end() - (table.curve->closed ? 1 : 0));
  if (table.curve->closed)  // spans may run past the seam
    for (std::size_t i = 0, m = vertexT.size(); i < m; ++i) vertexT.push_back(vertexT[i] + table.length);
  std::vector<double> out;
  double last = t0;
  for (int k = 1; k < n; ++k) {
    const double target = t0 + k * piece;
    double t = target;
    const auto it = std::lower_bound(vertexT.begin(), vertexT.end(), target);
    double best = std::numeric_limits<double>::infinity();
    for (auto j = it == vertexT.begin() ? it : it - 1; j != vertexT.end() && j <= it; ++j)
      if (std::abs(*j - target) < std::abs(best - target)) best = *j;
    if (std::abs(best - target) <= 0.3 * piece) t = best;
    if (t - last < 0.2 * piece || t1 - t < 0.2 * piece) t = target;
    out.push_back(t);
    last = t;
  }
  return out;
}

/** Segment length without one given: this many rod radii. */
constexpr double kSegmentRadii = 4.0;
/** Edges shorter than this share of the segment length join two sites at one place. */
constexpr double kCoincidentShare = 1e-9;
/** A first normal closer to the tangent than this (cosine) is replaced by an axis. */
constexpr double kNormalAlongTangent = 0.99;
/** 1 + cos of the angle between consecutive frames below which a curve folds back. */
constexpr double kFoldBack = 1e-6;

struct SiteRef {
  double t;
  int junction;
};

/** A planned rod node of one curve: arc length and the junction (root) it is attached to. */
struct PlannedNode {
  double t;
  int junction = -1;
};

}  // namespace

/** Builds a RodModel phase by phase (a friend of RodModel). */
struct RodModelBuilder {
  static RodModel build(const RodNetworkInput& input, const RodModelOptions& opt);

private:
  /** The curves' arc-length tables and each curve's segment length. */
  struct Curves {
    std::vector<CurveTable> tables;
    std::vector<double> segment;
  };
  static void checkOptions(const RodModelOptions& opt);
  static void setSection(RodModel& m, const RodNetworkInput& input, const RodModelOptions& opt);
  static void gatherJunctions(RodModel& m, const RodNetworkInput& input, const RodModelOptions& opt);
  static std::vector<std::vector<PlannedNode>> junctionNodes(const RodModel& m, const RodNetworkInput& input,
                                                             const Curves& cv, UnionFind& junctionSets);
  static int chooseComponent(RodModel& m, const Curves& cv, UnionFind& junctionSets, const RodModelOptions& opt);
  static std::vector<PlannedNode> planCurve(const CurveTable& tb, bool closed, const std::vector<PlannedNode>& fixed,
                                            double h);
  static void addCurve(RodModel& m, int c, bool closed, const CurveTable& tb, const std::vector<PlannedNode>& plan,
                       UnionFind& junctionSets, std::map<int, int>& bodyOfRoot);
  static void transportFrames(RodModel& m, const RodCurve& rc);
  static void numberDofs(RodModel& m);
  static void addBendTwist(RodModel& m);
  static void restStrains(RodModel& m);
  static void lumpMasses(RodModel& m, const RodNetworkInput& input);
};

RodModel RodModel::build(const RodNetworkInput& input, const RodModelOptions& options) {
  return RodModelBuilder::build(input, options);
}

RodModel RodModelBuilder::build(const RodNetworkInput& input, const RodModelOptions& opt) {
  validateRodInput(input);
  checkOptions(opt);
  RodModel m;
  setSection(m, input, opt);
  gatherJunctions(m, input, opt);
  Curves cv;
  for (const Polyline3& curve : input.curves) {
    cv.tables.emplace_back(curve);
    cv.segment.push_back(std::min(m.segmentLength_, cv.tables.back().length / opt.minSegmentsPerCurve));
  }
  UnionFind junctionSets(std::max(static_cast<int>(m.junctions_.size()), 1));
  const std::vector<std::vector<PlannedNode>> siteNodes = junctionNodes(m, input, cv, junctionSets);
  const int chosen = chooseComponent(m, cv, junctionSets, opt);
  // Nodes and edges of each modelled curve.
  m.inputToCurve_.assign(input.curves.size(), -1);
  std::map<int, int> bodyOfRoot;
  for (int c : m.components_[chosen].curves) {
    const bool closed = input.curves[c].closed;
    addCurve(m, c, closed, cv.tables[c], planCurve(cv.tables[c], closed, siteNodes[c], cv.segment[c]), junctionSets,
             bodyOfRoot);
  }
  const int junctionCount = static_cast<int>(m.junctions_.size());
  for (const auto& [root, body] : bodyOfRoot)
    for (int j = 0; j < junctionCount; ++j)
      if (junctionSets.find(j) == root) m.bodies_[body].junctions.push_back(j);
  numberDofs(m);
  addBendTwist(m);
  restStrains(m);
  lumpMasses(m, input);
  return m;
}

void RodModelBuilder::checkOptions(const RodModelOptions& opt) {
  if (!(std::isfinite(opt.segmentLength) && opt.segmentLength >= 0))
    throw InputError("segment length must be zero (automatic) or positive");
  if (opt.minSegmentsPerCurve < 3) throw InputError("each curve needs at least 3 segments");
  if (!(std::isfinite(opt.fusingDistance) && opt.fusingDistance >= 0))
    throw InputError("fusing distance must be zero (automatic) or positive");
}

void RodModelBuilder::setSection(RodModel& m, const RodNetworkInput& input, const RodModelOptions& opt) {
  const double r = input.rodRadius;
  m.radius_ = r;
  m.material_ = input.material;
  const double area = M_PI * r * r, second = 0.25 * M_PI * r * r * r * r, polar = 2.0 * second;
  m.ea_ = input.material.youngsModulus * area;
  m.ei_ = input.material.youngsModulus * second;
  m.gj_ = input.material.shearModulus() * polar;
  m.segmentLength_ = opt.segmentLength > 0 ? opt.segmentLength : kSegmentRadii * r;
}

void RodModelBuilder::gatherJunctions(RodModel& m, const RodNetworkInput& input, const RodModelOptions& opt) {
  m.junctions_ = input.junctions;
  m.explicitJunctions_ = static_cast<int>(input.junctions.size());
  if (!opt.fuseContacts) return;
  ContactOptions co;
  co.fusingDistance = opt.fusingDistance;
  co.spacing = opt.contactSpacing;
  for (const Junction& j : contactsToJunctions(findContacts(input, co))) m.junctions_.push_back(j);
}

std::vector<std::vector<PlannedNode>> RodModelBuilder::junctionNodes(const RodModel& m, const RodNetworkInput& input,
                                                                     const Curves& cv, UnionFind& junctionSets) {
  // Junction sites per curve; sites closer than half a segment share a node, so their
  // junctions become one body.
  const int curveCount = static_cast<int>(input.curves.size());
  const int junctionCount = static_cast<int>(m.junctions_.size());
  std::vector<std::vector<SiteRef>> sites(curveCount);
  for (int j = 0; j < junctionCount; ++j)
    for (const RodSite& s : m.junctions_[j].members) {
      const CurveTable& tb = cv.tables[s.curve];
      double t = tb.wrap(s.t);
      if (!input.curves[s.curve].closed) {
        if (t < 0.5 * cv.segment[s.curve]) t = 0.0;
        if (tb.length - t < 0.5 * cv.segment[s.curve]) t = tb.length;
      }
      sites[s.curve].push_back({t, j});
    }
  std::vector<std::vector<PlannedNode>> siteNodes(curveCount);
  for (int c = 0; c < curveCount; ++c) {
    auto& list = sites[c];
    std::stable_sort(list.begin(), list.end(), [](const SiteRef& a, const SiteRef& b) { return a.t < b.t; });
    auto& out = siteNodes[c];
    const double half = 0.5 * cv.segment[c];
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!out.empty() && list[i].t - list[i - 1].t < half) {
        junctionSets.unite(list[i].junction, out.back().junction);
        continue;
      }
      out.push_back({list[i].t, list[i].junction});
    }
    if (input.curves[c].closed && out.size() > 1 && out.front().t + cv.tables[c].length - list.back().t < half) {
      junctionSets.unite(out.back().junction, out.front().junction);
      out.pop_back();
    }
  }
  return siteNodes;
}

int RodModelBuilder::chooseComponent(RodModel& m, const Curves& cv, UnionFind& junctionSets,
                                     const RodModelOptions& opt) {
  // Components: curves joined through junctions (merged bodies join their curves too).
  const int curveCount = static_cast<int>(cv.tables.size());
  const int junctionCount = static_cast<int>(m.junctions_.size());
  UnionFind curveSets(curveCount);
  for (const Junction& j : m.junctions_)
    for (const RodSite& s : j.members) curveSets.unite(s.curve, j.members.front().curve);
  for (int j = 0; j < junctionCount; ++j)
    curveSets.unite(m.junctions_[j].members.front().curve, m.junctions_[junctionSets.find(j)].members.front().curve);
  std::map<int, int> componentOfRoot;
  for (int c = 0; c < curveCount; ++c) {
    const int root = curveSets.find(c);
    if (!componentOfRoot.count(root)) {
      componentOfRoot[root] = static_cast<int>(m.components_.size());
      m.components_.emplace_back();
    }
    RodComponent& comp = m.components_[componentOfRoot[root]];
    comp.curves.push_back(c);
    comp.length += cv.tables[c].length;
  }
  int chosen = opt.component;
  if (chosen < 0) {
    chosen = 0;
    for (int i = 1; i < static_cast<int>(m.components_.size()); ++i)
      if (m.components_[i].length > m.components_[chosen].length) chosen = i;
  } else if (chosen >= static_cast<int>(m.components_.size())) {
    std::ostringstream s;
    s << "component " << chosen << " requested, but the network has " << m.components_.size();
    throw InputError(s.str());
  }
  m.components_[chosen].modelled = true;
  return chosen;
}

std::vector<PlannedNode> RodModelBuilder::planCurve(const CurveTable& tb, bool closed,
                                                    const std::vector<PlannedNode>& fixed, double h) {
  std::vector<PlannedNode> plan;
  if (closed) {
    if (fixed.empty()) {
      plan.push_back({0.0});
      for (double t : spanNodes(tb, 0.0, tb.length, h)) plan.push_back({t});
    } else {
      for (std::size_t i = 0; i < fixed.size(); ++i) {
        const double t0 = fixed[i].t, t1 = i + 1 < fixed.size() ? fixed[i + 1].t : fixed[0].t + tb.length;
        plan.push_back(fixed[i]);
        for (double t : spanNodes(tb, t0, t1, h)) plan.push_back({tb.wrap(t)});
      }
    }
    return plan;
  }
  std::vector<PlannedNode> breaks = fixed;
  if (breaks.empty() || breaks.front().t > 0.0) breaks.insert(breaks.begin(), {0.0});
  if (breaks.back().t < tb.length) breaks.push_back({tb.length});
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    plan.push_back(breaks[i]);
    if (i + 1 < breaks.size())
      for (double t : spanNodes(tb, breaks[i].t, breaks[i + 1].t, h)) plan.push_back({t});
  }
  return plan;
}

void RodModelBuilder::addCurve(RodModel& m, int c, bool closed, const CurveTable& tb,
                               const std::vector<PlannedNode>& plan, UnionFind& junctionSets,
                               std::map<int, int>& bodyOfRoot) {
  RodCurve rc;
  rc.input = c;
  rc.closed = closed;
  rc.length = tb.length;
  const int curveIndex = static_cast<int>(m.curves_.size());
  m.inputToCurve_[c] = curveIndex;
  for (const PlannedNode& p : plan) {
    RodNode node;
    node.rest = tb.point(p.t);
    node.site = {c, p.t};
    node.normal = tb.normal(p.t);
    if (p.junction >= 0) {
      const int root = junctionSets.find(p.junction);
      auto [it, isNew] = bodyOfRoot.emplace(root, static_cast<int>(m.bodies_.size()));
      if (isNew) m.bodies_.emplace_back();
      node.body = it->second;
      m.bodies_[node.body].nodes.push_back(static_cast<int>(m.nodes_.size()));
    }
    rc.nodes.push_back(static_cast<int>(m.nodes_.size()));
    m.nodes_.push_back(node);
  }
  const int nodeCount = static_cast<int>(rc.nodes.size());
  for (int k = 0; k < (closed ? nodeCount : nodeCount - 1); ++k) {
    RodEdge e;
    e.a = rc.nodes[k];
    e.b = rc.nodes[(k + 1) % nodeCount];
    e.curve = curveIndex;
    const Eigen::Vector3d d = m.nodes_[e.b].rest - m.nodes_[e.a].rest;
    e.restLength = d.norm();
    if (e.restLength <= kCoincidentShare * m.segmentLength_) {
      std::ostringstream s;
      s << "curve " << c << " has two junction sites at the same place (t = " << m.nodes_[e.a].site.t << ")";
      throw InputError(s.str());
    }
    e.restTangent = d / e.restLength;
    rc.edges.push_back(static_cast<int>(m.edges_.size()));
    m.edges_.push_back(e);
  }
  transportFrames(m, rc);
  m.curves_.push_back(std::move(rc));
}

void RodModelBuilder::transportFrames(RodModel& m, const RodCurve& rc) {
  // Reference frames by parallel transport along the curve, starting from the surface normal
  // where known (any perpendicular does for a round rod).
  for (std::size_t k = 0; k < rc.edges.size(); ++k) {
    RodEdge& e = m.edges_[rc.edges[k]];
    Eigen::Vector3d d;
    if (k == 0) {
      d = m.nodes_[e.a].normal;
      if (d.squaredNorm() == 0.0 || std::abs(d.dot(e.restTangent)) > kNormalAlongTangent) {
        Eigen::Index axis;
        e.restTangent.cwiseAbs().minCoeff(&axis);
        d = Eigen::Vector3d::Unit(axis);
      }
    } else {
      const RodEdge& prev = m.edges_[rc.edges[k - 1]];
      const auto v = rodkernel::transport(ad::vec(prev.restTangent), ad::vec(e.restTangent), ad::vec(prev.restFrame));
      d = Eigen::Vector3d(v.x, v.y, v.z);
    }
    e.restFrame = (d - d.dot(e.restTangent) * e.restTangent).normalized();
  }
}

void RodModelBuilder::numberDofs(RodModel& m) {
  // Free node positions, edge twists, then bodies.
  int dof = 0;
  for (RodNode& n : m.nodes_)
    if (n.body < 0) {
      n.dof = dof;
      dof += 3;
    }
  for (RodEdge& e : m.edges_) e.dof = dof++;
  for (RodBody& b : m.bodies_) {
    b.dof = dof;
    dof += 6;
    b.restCenter.setZero();
    for (int n : b.nodes) b.restCenter += m.nodes_[n].rest;
    b.restCenter /= static_cast<double>(b.nodes.size());
    for (int n : b.nodes) m.nodes_[n].offset = m.nodes_[n].rest - b.restCenter;
  }
  m.dofCount_ = dof;
}

void RodModelBuilder::addBendTwist(RodModel& m) {
  // At a free node between its two edges; at an attached node between the body and each
  // incident edge, over that edge's half (a body with one through curve then behaves like the
  // plain rod: two halves in series).
  for (const RodCurve& rc : m.curves_) {
    const int n = static_cast<int>(rc.nodes.size()), edges = static_cast<int>(rc.edges.size());
    for (int k = 0; k < n; ++k) {
      const int prev = rc.closed ? rc.edges[(k + n - 1) % n] : (k > 0 ? rc.edges[k - 1] : -1);
      const int next = rc.closed ? rc.edges[k] : (k < edges ? rc.edges[k] : -1);
      const RodNode& node = m.nodes_[rc.nodes[k]];
      if (node.body >= 0) {
        if (prev >= 0) m.bendTwist_.push_back({{prev, -1}, {prev, node.body}, 0.5 * m.edges_[prev].restLength});
        if (next >= 0) m.bendTwist_.push_back({{next, node.body}, {next, -1}, 0.5 * m.edges_[next].restLength});
      } else if (prev >= 0 && next >= 0) {
        m.bendTwist_.push_back({{prev, -1}, {next, -1}, 0.5 * (m.edges_[prev].restLength + m.edges_[next].restLength)});
      }
    }
  }
}

void RodModelBuilder::restStrains(RodModel& m) {
  // From the same kernel as the energy, so the rest state is exactly stress free.
  const std::array<double, rodkernel::LocalDofs::kMax> zeros{};
  const auto restSlot = [&](const FrameSide& side) {
    rodkernel::FrameSlot f;
    const RodEdge& e = m.edges_[side.edge];
    f.body = side.body >= 0;
    f.var = 0;
    f.a.pos = f.b.pos = 0;
    f.a.base = m.nodes_[e.a].rest;
    f.b.base = m.nodes_[e.b].rest;
    f.tangent = e.restTangent;
    f.director = e.restFrame;
    return f;
  };
  for (BendTwistElement& el : m.bendTwist_) {
    const auto A = rodkernel::materialFrame(restSlot(el.a), zeros.data());
    const auto B = rodkernel::materialFrame(restSlot(el.b), zeros.data());
    if (1.0 + ad::dot(A.t, B.t) < kFoldBack) {
      const RodNode& at = m.nodes_[m.edges_[el.a.edge].b];
      std::ostringstream s;
      s << "curve " << at.site.curve << " folds back on itself near t = " << at.site.t;
      throw InputError(s.str());
    }
    double k1, k2, tw;
    rodkernel::bendTwistStrains(A, B, 0.0, k1, k2, tw);
    el.restCurvature = {k1, k2};
    el.restTwist = tw;
  }
}

void RodModelBuilder::lumpMasses(RodModel& m, const RodNetworkInput& input) {
  // rho A over each node's Voronoi length; rotary inertia of the twist rho J |e|.
  const double r = input.rodRadius, rho = input.material.density;
  const double area = M_PI * r * r, polar = 0.5 * M_PI * r * r * r * r;
  for (const RodEdge& e : m.edges_) {
    m.nodes_[e.a].mass += 0.5 * rho * area * e.restLength;
    m.nodes_[e.b].mass += 0.5 * rho * area * e.restLength;
  }
  for (RodEdge& e : m.edges_) e.inertia = rho * polar * e.restLength;
  for (RodBody& b : m.bodies_) {
    double spread = 0.0;
    for (int n : b.nodes) {
      b.mass += m.nodes_[n].mass;
      spread += m.nodes_[n].mass * m.nodes_[n].offset.squaredNorm();
    }
    // Isotropic part of sum m (|d|^2 I - d d^T), plus a solid ball of the rod radius so a body
    // with all its nodes at the centre still has rotary inertia.
    b.inertia = (2.0 / 3.0) * spread + 0.4 * b.mass * r * r;
  }
}

Eigen::VectorXd RodModel::lumpedMass() const {
  Eigen::VectorXd mass(dofCount_);
  for (const RodNode& n : nodes_)
    if (n.body < 0) mass.segment<3>(n.dof).setConstant(n.mass);
  for (const RodEdge& e : edges_) mass[e.dof] = e.inertia;
  for (const RodBody& b : bodies_) {
    mass.segment<3>(b.dof).setConstant(b.mass);
    mass.segment<3>(b.dof + 3).setConstant(b.inertia);
  }
  return mass;
}

int RodModel::curveOfInput(int c) const {
  return c >= 0 && c < static_cast<int>(inputToCurve_.size()) ? inputToCurve_[c] : -1;
}

double RodModel::arcDistance(int a, int b) const {
  const RodNode &na = nodes_.at(a), &nb = nodes_.at(b);
  if (na.site.curve != nb.site.curve) return std::numeric_limits<double>::infinity();
  const RodCurve& c = curves_[inputToCurve_[na.site.curve]];
  const double d = std::abs(na.site.t - nb.site.t);
  return c.closed ? std::min(d, c.length - d) : d;
}

}  // namespace cw::core
