#include "core/library/svg_path.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace cw::core {
namespace {

using Eigen::Vector2d;

/** A cursor over path data with the SVG number, flag and separator rules. */
class Scanner {
public:
  explicit Scanner(const std::string& s) : s_(s) {}

  int position() const { return static_cast<int>(i_) + 1; }
  bool atEnd() {
    skipSpace();
    return i_ >= s_.size();
  }
  char peek() {
    skipSpace();
    return i_ < s_.size() ? s_[i_] : '\0';
  }
  char take() { return s_[i_++]; }
  /** True when a number (not a command letter) comes next, after optional separators. */
  bool numberAhead() {
    skipSeparators();
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
  }
  void skipSeparators() {
    skipSpace();
    if (i_ < s_.size() && s_[i_] == ',') {
      ++i_;
      skipSpace();
    }
  }
  double number(const char* what) {
    skipSeparators();
    const std::size_t start = i_;
    std::size_t j = i_;
    if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
    std::size_t digits = 0;
    while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j, ++digits;
    if (j < s_.size() && s_[j] == '.') {
      ++j;
      while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j, ++digits;
    }
    if (digits == 0) fail(start, std::string("expected a number (") + what + ")");
    if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
      std::size_t expDigits = 0;
      while (k < s_.size() && std::isdigit(static_cast<unsigned char>(s_[k]))) ++k, ++expDigits;
      if (expDigits == 0) fail(start, std::string("malformed exponent in a number (") + what + ")");
      j = k;
    }
    const double v = std::strtod(s_.substr(start, j - start).c_str(), nullptr);
    if (!std::isfinite(v)) fail(start, std::string("number out of range (") + what + ")");
    i_ = j;
    return v;
  }
  bool flag(const char* what) {
    skipSeparators();
    if (i_ < s_.size() && (s_[i_] == '0' || s_[i_] == '1')) return s_[i_++] == '1';
    fail(i_, std::string("expected an arc flag 0 or 1 (") + what + ")");
  }
  Vector2d pair(const char* what) {
    const double x = number(what);
    const double y = number(what);
    return {x, y};
  }
  [[noreturn]] void fail(std::size_t at, const std::string& why) const {
    std::string near = s_.substr(at, 12);
    for (char& c : near)
      if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    throw PathDataError(static_cast<int>(at) + 1,
                        why + " at character " + std::to_string(at + 1) +
                            (near.empty() ? std::string(" (end of data)") : " near \"" + near + "\""));
  }
  [[noreturn]] void failHere(const std::string& why) { fail(i_, why); }
  /** Letters at the cursor (a transform name), after optional separators. */
  std::string word() {
    skipSeparators();
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[i_]))) ++i_;
    return s_.substr(start, i_ - start);
  }
  void expect(char c, const std::string& why) {
    skipSpace();
    if (i_ >= s_.size() || s_[i_] != c) failHere(why);
    ++i_;
  }

private:
  void skipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\f'))
      ++i_;
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

Vector2d cubicAt(const Vector2d& p0, const Vector2d& p1, const Vector2d& p2, const Vector2d& p3, double t) {
  const double s = 1 - t;
  return s * s * s * p0 + 3 * s * s * t * p1 + 3 * s * t * t * p2 + t * t * t * p3;
}

double angleBetween(const Vector2d& u, const Vector2d& v) {
  return std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
}

/** Points of an elliptical arc (SVG 1.1 implementation notes F.6.5, F.6.6: endpoint to centre
 *  parameterisation, radii scaled up when too small to span the end points). */
void appendArc(std::vector<Vector2d>& out, const Vector2d& p1, double rx, double ry, double phiDeg, bool large,
               bool sweep, const Vector2d& p2) {
  if (p1 == p2) return;
  rx = std::abs(rx);
  ry = std::abs(ry);
  if (rx == 0 || ry == 0) {  // a straight line, per the specification
    out.push_back(p2);
    return;
  }
  const double phi = phiDeg * M_PI / 180.0, c = std::cos(phi), s = std::sin(phi);
  const Vector2d h = 0.5 * (p1 - p2);
  const Vector2d q(c * h.x() + s * h.y(), -s * h.x() + c * h.y());
  const double lambda = q.x() * q.x() / (rx * rx) + q.y() * q.y() / (ry * ry);
  if (lambda > 1) {
    rx *= std::sqrt(lambda);
    ry *= std::sqrt(lambda);
  }
  const double num = rx * rx * ry * ry - rx * rx * q.y() * q.y() - ry * ry * q.x() * q.x();
  const double den = rx * rx * q.y() * q.y() + ry * ry * q.x() * q.x();
  const double coef = (large != sweep ? 1.0 : -1.0) * std::sqrt(std::max(0.0, num / den));
  const Vector2d cq(coef * rx * q.y() / ry, -coef * ry * q.x() / rx);
  const Vector2d centre = Vector2d(c * cq.x() - s * cq.y(), s * cq.x() + c * cq.y()) + 0.5 * (p1 + p2);
  const Vector2d u((q.x() - cq.x()) / rx, (q.y() - cq.y()) / ry);
  const Vector2d v((-q.x() - cq.x()) / rx, (-q.y() - cq.y()) / ry);
  const double theta1 = angleBetween(Vector2d(1, 0), u);
  double delta = angleBetween(u, v);
  if (!sweep && delta > 0) delta -= 2 * M_PI;
  if (sweep && delta < 0) delta += 2 * M_PI;
  const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(delta) / (M_PI / 4) - 1e-9)));
  for (int k = 1; k < steps; ++k) {
    const double th = theta1 + delta * k / steps;
    out.emplace_back(centre.x() + rx * c * std::cos(th) - ry * s * std::sin(th),
                     centre.y() + rx * s * std::cos(th) + ry * c * std::sin(th));
  }
  out.push_back(p2);  // exactly the end point, not a rounded copy
}

/** Drops consecutive duplicates and a closed subpath's repeated start; keeps it if usable. */
void finishSubpath(std::vector<PathPoints>& out, PathPoints sub) {
  std::vector<Vector2d> pts;
  for (const Vector2d& p : sub.points)
    if (pts.empty() || p != pts.back()) pts.push_back(p);
  if (sub.closed && pts.size() > 1 && pts.back() == pts.front()) pts.pop_back();
  if (pts.size() < 2) return;
  if (pts.size() < 3) sub.closed = false;  // a closed two-point path is a line drawn twice
  sub.points = std::move(pts);
  out.push_back(std::move(sub));
}


/** The path data parser's state: what is built so far stays valid when a command fails, so a
 *  lenient caller can keep it (each segment is added only once all its numbers are read). */
struct PathParser {
  explicit PathParser(const std::string& d) : sc(d) {}
  Scanner sc;
  std::vector<PathPoints> out;
  PathPoints sub;
  Vector2d cur{0, 0}, start{0, 0}, lastCubic{0, 0}, lastQuad{0, 0};
  char prevCmd = 0;

  void run() {
    bool first = true;
    while (!sc.atEnd()) {
      const char c = sc.peek();
      const int cmdPos = sc.position();
      if (!std::isalpha(static_cast<unsigned char>(c)))
        sc.failHere(prevCmd ? "expected a command letter" : "path data must begin with a moveto (M or m)");
      sc.take();
      if (first && c != 'M' && c != 'm')
        sc.fail(static_cast<std::size_t>(cmdPos - 1), "path data must begin with a moveto (M or m)");
      first = false;
      const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (std::string("MLHVCSQTAZ").find(up) == std::string::npos)
        sc.fail(static_cast<std::size_t>(cmdPos - 1), std::string("unknown path command '") + c + "'");
      if (up == 'Z') closePath();
      else command(up, c != up);
    }
    finishSubpath(out, std::move(sub));
  }

  void closePath() {
    sub.closed = true;
    finishSubpath(out, std::move(sub));
    sub = PathPoints{};
    cur = start;
    prevCmd = 'Z';
    // After Z a drawing command starts a new subpath at the same point (SVG 1.1, 8.3.3).
    sub.points.push_back(start);
  }

  /** One command letter and its implicit repeats. */
  void command(char cmd, bool rel) {
    bool once = true;
    while (once || sc.numberAhead()) {
      once = false;
      const Vector2d base = rel ? cur : Vector2d(0, 0);
      if (cmd == 'M') {
        const Vector2d p = base + sc.pair("moveto coordinates");
        finishSubpath(out, std::move(sub));
        sub = PathPoints{};
        sub.points.push_back(p);
        cur = start = p;
        cmd = 'L';  // further pairs are implicit linetos (relative after 'm')
        prevCmd = 'M';
        continue;
      }
      segment(cmd, rel, base);
      prevCmd = cmd;
    }
  }

  void segment(char cmd, bool rel, const Vector2d& base) {
    switch (cmd) {
      case 'L': cur = base + sc.pair("lineto coordinates"); sub.points.push_back(cur); break;
      case 'H': cur.x() = (rel ? cur.x() : 0) + sc.number("horizontal lineto x"); sub.points.push_back(cur); break;
      case 'V': cur.y() = (rel ? cur.y() : 0) + sc.number("vertical lineto y"); sub.points.push_back(cur); break;
      case 'C':
      case 'S': {
        Vector2d c1;
        if (cmd == 'C') c1 = base + sc.pair("curveto control point");
        else c1 = (prevCmd == 'C' || prevCmd == 'S') ? Vector2d(2 * cur - lastCubic) : cur;
        const Vector2d c2 = base + sc.pair("curveto control point");
        const Vector2d p = base + sc.pair("curveto end point");
        sub.points.push_back(cubicAt(cur, c1, c2, p, 1.0 / 3));
        sub.points.push_back(cubicAt(cur, c1, c2, p, 2.0 / 3));
        sub.points.push_back(p);
        lastCubic = c2;
        cur = p;
        break;
      }
      case 'Q':
      case 'T': {
        Vector2d q;
        if (cmd == 'Q') q = base + sc.pair("quadratic control point");
        else q = (prevCmd == 'Q' || prevCmd == 'T') ? Vector2d(2 * cur - lastQuad) : cur;
        const Vector2d p = base + sc.pair("quadratic end point");
        for (double t : {1.0 / 3, 2.0 / 3}) sub.points.push_back((1 - t) * (1 - t) * cur + 2 * (1 - t) * t * q + t * t * p);
        sub.points.push_back(p);
        lastQuad = q;
        cur = p;
        break;
      }
      case 'A': {
        const double rx = sc.number("arc x radius");
        const double ry = sc.number("arc y radius");
        const double rot = sc.number("arc rotation");
        const bool large = sc.flag("large-arc flag");
        const bool sweep = sc.flag("sweep flag");
        const Vector2d p = base + sc.pair("arc end point");
        appendArc(sub.points, cur, rx, ry, rot, large, sweep, p);
        cur = p;
        break;
      }
    }
  }
};

}  // namespace

std::vector<PathPoints> parsePathData(const std::string& d, std::optional<PathDataError>* stoppedAt) {
  PathParser parser(d);
  try {
    parser.run();
  } catch (const PathDataError& e) {
    if (!stoppedAt) throw;
    *stoppedAt = e;
    finishSubpath(parser.out, std::move(parser.sub));  // what came before the bad command
  }
  return std::move(parser.out);
}

Eigen::Matrix3d parseTransform(const std::string& text) {
  Scanner sc(text);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  while (true) {
    sc.skipSeparators();
    if (sc.atEnd()) break;
    const int at = sc.position() - 1;
    const std::string name = sc.word();
    if (name.empty()) sc.failHere("expected a transform name");
    sc.expect('(', "expected '(' after '" + name + "'");
    std::vector<double> a;
    while (sc.numberAhead()) a.push_back(sc.number((name + " argument").c_str()));
    sc.expect(')', "expected ')' to close '" + name + "'");
    auto arity = [&](std::initializer_list<std::size_t> allowed) {
      for (std::size_t n : allowed)
        if (a.size() == n) return;
      sc.fail(static_cast<std::size_t>(at), name + " takes " + std::to_string(*allowed.begin()) +
                                                 (allowed.size() > 1 ? " or " + std::to_string(*(allowed.end() - 1)) : "") +
                                                 " numbers, not " + std::to_string(a.size()));
    };
    Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
    if (name == "matrix") {
      arity({6});
      t << a[0], a[2], a[4], a[1], a[3], a[5], 0, 0, 1;
    } else if (name == "translate") {
      arity({1, 2});
      t(0, 2) = a[0];
      t(1, 2) = a.size() > 1 ? a[1] : 0.0;
    } else if (name == "scale") {
      arity({1, 2});
      t(0, 0) = a[0];
      t(1, 1) = a.size() > 1 ? a[1] : a[0];
    } else if (name == "rotate") {
      arity({1, 3});
      const double r = a[0] * M_PI / 180.0, c = std::cos(r), s = std::sin(r);
      const double cx = a.size() > 1 ? a[1] : 0.0, cy = a.size() > 1 ? a[2] : 0.0;
      // rotate(a, cx, cy) = translate(cx, cy) rotate(a) translate(-cx, -cy)
      t << c, -s, cx - c * cx + s * cy, s, c, cy - s * cx - c * cy, 0, 0, 1;
    } else if (name == "skewX") {
      arity({1});
      t(0, 1) = std::tan(a[0] * M_PI / 180.0);
    } else if (name == "skewY") {
      arity({1});
      t(1, 0) = std::tan(a[0] * M_PI / 180.0);
    } else {
      sc.fail(static_cast<std::size_t>(at), "unknown transform '" + name + "'");
    }
    m = m * t;  // the list applies right to left: the last transform acts on points first
  }
  return m;
}

std::vector<Eigen::Vector2d> parsePointList(const std::string& text) {
  Scanner sc(text);
  std::vector<Vector2d> pts;
  while (!sc.atEnd()) pts.push_back(sc.pair("point coordinates"));
  return pts;
}

}  // namespace cw::core
