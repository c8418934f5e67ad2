#include "core/solver/network_json.h"

#include "core/util/input_error.h"
#include "core/util/json_text.h"

namespace cw::core {
namespace {

using nlohmann::json;

const json& field(const json& obj, const char* name, const std::string& where) {
  if (!obj.is_object()) throw InputError(where + " must be an object");
  auto it = obj.find(name);
  if (it == obj.end()) throw InputError(where + ": missing field '" + name + "'");
  return *it;
}

double number(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  if (!v.is_number()) throw InputError(where + "." + name + " must be a number");
  return v.get<double>();
}

int integer(const json& obj, const char* name, const std::string& where) {
  return jsonInt(field(obj, name, where), where + "." + name);
}

bool boolean(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  if (!v.is_boolean()) throw InputError(where + "." + name + " must be true or false");
  return v.get<bool>();
}

const json& array(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  if (!v.is_array()) throw InputError(where + "." + name + " must be an array");
  return v;
}

std::optional<double> optionalNumber(const json& obj, const char* name, const std::string& where) {
  const json& v = field(obj, name, where);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) throw InputError(where + "." + name + " must be a number or null");
  return v.get<double>();
}

std::vector<double> numbers(const json& a, const std::string& where) {
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // JSON has no NaN; nlohmann writes non-finite numbers as null.
    if (!a[i].is_number()) throw InputError(where + "[" + std::to_string(i) + "] must be a finite number");
    out.push_back(a[i].get<double>());
  }
  return out;
}

json point(const SurfacePoint& p) { return json::array({p.face, p.u, p.v}); }

SurfacePoint point(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number_integer() || !j[1].is_number() || !j[2].is_number())
    throw InputError(where + " must be [face, u, v] with an integer face");
  return {jsonInt(j[0], where + " face"), j[1].get<double>(), j[2].get<double>()};
}

// Rethrows the network's own refusal with the element's name in front.
template <class F>
auto named(const std::string& where, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

}  // namespace

json networkToJson(const Network& network) {
  const NetworkParameters& p = network.parameters();
  const Stiffness& s = p.stiffness;
  json curves = json::array();
  for (int c = 0; c < network.curveCount(); ++c) {
    const EmbeddedCurve& curve = network.curve(c);
    json pts = json::array();
    for (const SurfacePoint& q : curve.points) pts.push_back(point(q));
    curves.push_back({{"closed", curve.rest.closed},
                      {"rest", {{"edge_lengths", curve.rest.edgeLengths}, {"curvatures", curve.rest.curvatures}}},
                      {"points", pts},
                      {"scale", curve.scale},
                      {"target_scale", curve.targetScale ? json(*curve.targetScale) : json(nullptr)},
                      {"locked", network.isLocked(c)}});
  }
  json connections = json::array();
  for (const Connection& c : network.connections())
    connections.push_back({{"curve_a", c.curveA}, {"t_a", c.tA}, {"curve_b", c.curveB}, {"t_b", c.tB},
                           {"angle", c.angle ? json(*c.angle) : json(nullptr)},
                           {"slide_a", c.slideA}, {"slide_b", c.slideB}});
  json pins = json::array();
  for (const Pin& pin : network.pins()) pins.push_back({{"curve", pin.curve}, {"vertex", pin.vertex}, {"at", point(pin.at)}});
  json pulls = json::array();
  for (const Pull& pl : network.pulls())
    pulls.push_back({{"curve", pl.curve}, {"t", pl.t}, {"target", {pl.target.x(), pl.target.y(), pl.target.z()}}});
  return {{"face_count", network.faceCount()},
          {"parameters",
           {{"rod_radius", p.rodRadius},
            {"d_max", p.dMax},
            {"connection_clearance", p.connectionClearance},
            {"stiffness",
             {{"intersection", s.intersection}, {"contact", s.contact}, {"pull", s.pull}, {"tangent", s.tangent},
              {"bending", s.bending}, {"stretching", s.stretching}, {"scale", s.scale}}}}},
          {"curves", curves},
          {"connections", connections},
          {"pins", pins},
          {"pulls", pulls}};
}

Network networkFromJson(const json& j, std::optional<int> faceCount) {
  const std::string W = "network";
  const int faces = integer(j, "face_count", W);
  if (faceCount && faces != *faceCount)
    throw InputError("network: it was made for a surface with " + std::to_string(faces) + " faces, this one has " +
                     std::to_string(*faceCount));
  Network net = named(W, [&] { return Network(faces); });

  const json& pj = field(j, "parameters", W);
  NetworkParameters p;
  const std::string PW = W + ".parameters";
  p.rodRadius = number(pj, "rod_radius", PW);
  p.dMax = number(pj, "d_max", PW);
  p.connectionClearance = number(pj, "connection_clearance", PW);
  const json& sj = field(pj, "stiffness", PW);
  const std::string SW = PW + ".stiffness";
  p.stiffness = {number(sj, "intersection", SW), number(sj, "contact", SW),  number(sj, "pull", SW),
                 number(sj, "tangent", SW),      number(sj, "bending", SW),  number(sj, "stretching", SW),
                 number(sj, "scale", SW)};
  named(PW, [&] { net.setParameters(p); });

  const json& cs = array(j, "curves", W);
  for (std::size_t c = 0; c < cs.size(); ++c) {
    const std::string CW = W + ".curves[" + std::to_string(c) + "]";
    const json& cj = cs[c];
    EmbeddedCurve curve;
    const bool closed = boolean(cj, "closed", CW);
    const json& rj = field(cj, "rest", CW);
    const std::vector<double> lengths = numbers(array(rj, "edge_lengths", CW + ".rest"), CW + ".rest.edge_lengths");
    const std::vector<double> kappas = numbers(array(rj, "curvatures", CW + ".rest"), CW + ".rest.curvatures");
    curve.rest = named(CW + ".rest", [&] { return makeRestShape(lengths, kappas, closed); });
    const json& pts = array(cj, "points", CW);
    for (std::size_t i = 0; i < pts.size(); ++i) curve.points.push_back(point(pts[i], CW + ".points[" + std::to_string(i) + "]"));
    curve.scale = number(cj, "scale", CW);
    curve.targetScale = optionalNumber(cj, "target_scale", CW);
    named(CW, [&] { return net.addCurve(curve); });
    if (boolean(cj, "locked", CW)) net.setLocked(int(c), true);
  }
  const json& cn = array(j, "connections", W);
  for (std::size_t k = 0; k < cn.size(); ++k) {
    const std::string KW = W + ".connections[" + std::to_string(k) + "]";
    Connection c;
    c.curveA = integer(cn[k], "curve_a", KW);
    c.tA = number(cn[k], "t_a", KW);
    c.curveB = integer(cn[k], "curve_b", KW);
    c.tB = number(cn[k], "t_b", KW);
    c.angle = optionalNumber(cn[k], "angle", KW);
    c.slideA = boolean(cn[k], "slide_a", KW);
    c.slideB = boolean(cn[k], "slide_b", KW);
    named(KW, [&] { return net.addConnection(c); });
  }
  const json& ps = array(j, "pins", W);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::string KW = W + ".pins[" + std::to_string(k) + "]";
    Pin pin{integer(ps[k], "curve", KW), integer(ps[k], "vertex", KW), point(field(ps[k], "at", KW), KW + ".at")};
    // A stored pin already holds its vertex at its point: adding it again must not move it.
    if (pin.curve >= 0 && pin.curve < net.curveCount() && pin.vertex >= 0 &&
        pin.vertex < net.curve(pin.curve).rest.vertexCount() && !(net.curve(pin.curve).points[pin.vertex] == pin.at))
      throw InputError(KW + ": the pinned vertex is not at its pin");
    named(KW, [&] { return net.addPin(pin); });
  }
  const json& pl = array(j, "pulls", W);
  std::vector<Pull> pulls;
  for (std::size_t k = 0; k < pl.size(); ++k) {
    const std::string KW = W + ".pulls[" + std::to_string(k) + "]";
    const std::vector<double> t = numbers(array(pl[k], "target", KW), KW + ".target");
    if (t.size() != 3) throw InputError(KW + ".target must be [x, y, z]");
    pulls.push_back({integer(pl[k], "curve", KW), number(pl[k], "t", KW), Eigen::Vector3d(t[0], t[1], t[2])});
  }
  named(W + ".pulls", [&] { net.setPulls(pulls); });
  return net;
}

}  // namespace cw::core
