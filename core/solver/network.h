#pragma once
#include "core/solver/curve_model.h"

#include <Eigen/Core>
#include <optional>
#include <set>
#include <vector>

namespace cw::core {

/** Stiffness coefficients of the energies of section 3 (mu_* in the paper); defaults are those
 *  of section 6.1. All must be finite and >= 0 (0 switches a term off). */
struct Stiffness {
  double intersection = 1.0;  ///< mu_i, barrier (eq. 5)
  double contact = 1e7;       ///< mu_c, contact spring (eq. 6)
  double pull = 1e3;          ///< mu_p, pull (eq. 8)
  double tangent = 100.0;     ///< mu_t, tangent angle at a connection (eq. 7)
  double bending = 5.0;       ///< mu_bend (eq. 3)
  double stretching = 1e3;    ///< mu_stretch (eq. 4)
  double scale = 100.0;       ///< mu_scale (eq. 9)
  bool operator==(const Stiffness&) const = default;
};

/** Per-network physical parameters. Lengths in model units. */
struct NetworkParameters {
  Stiffness stiffness;
  double rodRadius = 0.01;  ///< printed radius; d_min = rodRadius / 2 (section 3.3)
  double dMax = 0.02;       ///< barrier support: pairs farther apart than this feel nothing
  /** Around a connection, edge pairs of the two connected curves closer (in scaled arc length)
   *  than this to the connection point are exempt from the barrier and the crossing check:
   *  connected curves are meant to touch there. */
  double connectionClearance = 0.04;
  double dMin() const { return 0.5 * rodRadius; }
  bool operator==(const NetworkParameters&) const = default;
};

/** A persistent contact between two curves (eq. 6), optionally with a target angle between
 *  their tangents (eq. 7). t is rest arc length on each curve; a sliding side makes its t a
 *  degree of freedom of the solver. */
struct Connection {
  int curveA = -1;
  double tA = 0.0;
  int curveB = -1;
  double tB = 0.0;
  std::optional<double> angle{};  ///< radians in [0, pi]
  bool slideA = false;
  bool slideB = false;
  bool operator==(const Connection&) const = default;
};

/** A curve vertex held at a surface point: the vertex is moved there and carries no DOFs. */
struct Pin {
  int curve = -1;
  int vertex = -1;
  SurfacePoint at;
  bool operator==(const Pin&) const = default;
};

/** The pull of eq. 8: the curve point at rest arc length t drawn toward a 3D target. */
struct Pull {
  int curve = -1;
  double t = 0.0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  bool operator==(const Pull&) const = default;
};

/** Curves embedded in one surface (given by its face count), their connections, pins, pulls and
 *  locks. Every mutator validates its input first and throws InputError naming the problem,
 *  leaving the network unchanged. */
class Network {
public:
  /** A network on a surface with `faceCount` faces (0: not on a surface yet; it then holds no
   *  curves, as no surface point is valid). */
  explicit Network(int faceCount);

  int faceCount() const { return faceCount_; }
  const NetworkParameters& parameters() const { return parameters_; }
  void setParameters(const NetworkParameters& p);

  const std::vector<EmbeddedCurve>& curves() const { return curves_; }
  const EmbeddedCurve& curve(int i) const;
  int curveCount() const { return static_cast<int>(curves_.size()); }
  /** Adds a curve; returns its index. The points must match the rest vertices in number. */
  int addCurve(EmbeddedCurve curve);
  /** Removes a curve with its connections, pins and pulls; later curves move down by one. */
  void removeCurve(int curve);
  /** Replaces a curve's configuration (points and scale), as the solver does after a step.
   *  Pinned vertices must stay at their pins. */
  void setCurveState(int curve, const std::vector<SurfacePoint>& points, double scale);
  void setTargetScale(int curve, std::optional<double> target);

  const std::vector<Connection>& connections() const { return connections_; }
  int addConnection(const Connection& c);
  void setConnection(int index, const Connection& c);
  void removeConnection(int index);

  const std::vector<Pin>& pins() const { return pins_; }
  /** Pins a vertex (moving it to the pin's point). One pin per vertex. */
  int addPin(const Pin& pin);
  void removePin(int index);
  bool isPinned(int curve, int vertex) const;

  const std::vector<Pull>& pulls() const { return pulls_; }
  void setPulls(const std::vector<Pull>& pulls);

  const std::set<int>& locked() const { return locked_; }
  void setLocked(int curve, bool locked);
  bool isLocked(int curve) const { return locked_.count(curve) != 0; }

  /** Throws InputError unless p lies on this network's surface (face in range, finite (u, v)
   *  inside the triangle up to 1e-12). */
  void checkSurfacePoint(const SurfacePoint& p, const std::string& what) const;

  bool operator==(const Network&) const = default;

private:
  void checkCurveIndex(int curve, const std::string& what) const;
  void checkConnection(const Connection& c) const;
  void checkPull(const Pull& p) const;

  int faceCount_ = 0;
  NetworkParameters parameters_;
  std::vector<EmbeddedCurve> curves_;
  std::vector<Connection> connections_;
  std::vector<Pin> pins_;
  std::vector<Pull> pulls_;
  std::set<int> locked_;
};

/** Throws InputError when a parameter is non-finite, a stiffness negative, the rod radius not
 *  positive, dMax not above d_min or the connection clearance negative. */
void validateNetworkParameters(const NetworkParameters& p);

}  // namespace cw::core
