#pragma once
#include "core/analysis/rod_input.h"

#include <Eigen/Core>
#include <vector>

namespace cw::core {

/** How a curve network becomes a rod model. */
struct RodModelOptions {
  /** Target rod edge length in mm; 0 picks 4 rod radii. Curves are down-sampled to it, keeping
   *  every junction site as a node. */
  double segmentLength = 0.0;
  /** Each curve gets at least this many edges, however short it is (>= 3). */
  int minSegmentsPerCurve = 8;
  /** Curves closer than the fusing distance fuse when printed: treat them as joined there. */
  bool fuseContacts = true;
  /** 0 picks twice the rod radius (the two rods touch). */
  double fusingDistance = 0.0;
  /** Along a long run of contact, one junction per this much arc length; 0 picks 10 radii. */
  double contactSpacing = 0.0;
  /** Which connected component (index into RodModel::components()) to model; -1 the largest by
   *  curve length. The others are reported, not modelled, so they add no rigid modes. */
  int component = -1;
};

/** A connected piece of the network: the input curves joined to each other by junctions. */
struct RodComponent {
  std::vector<int> curves;
  double length = 0.0;   ///< total curve length, mm
  bool modelled = false;
};

/** A rod node. Free nodes carry three position DOFs; a node attached to a junction body has
 *  none: it sits at the body's centre plus its rest offset, rotated with the body. */
struct RodNode {
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  RodSite site;                                    ///< input curve and arc length
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();///< surface normal if the input had normals
  int dof = -1;                                    ///< first position DOF, -1 when attached
  int body = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();///< rest position minus body rest centre
  double mass = 0.0;                               ///< lumped: rho A times the Voronoi length
};

/** A rod edge from node a to node b (in curve direction) with its twist DOF theta, the angle of
 *  the material frame about the tangent measured from the reference frame. */
struct RodEdge {
  int a = -1, b = -1;
  int curve = -1;  ///< index into RodModel::curves()
  int dof = -1;
  double restLength = 0.0;
  Eigen::Vector3d restTangent = Eigen::Vector3d::UnitX();
  Eigen::Vector3d restFrame = Eigen::Vector3d::UnitY();  ///< first material director at rest
  double inertia = 0.0;  ///< lumped rotary inertia about the tangent, rho J |e|
};

/** A junction as a rigid body: centre (3 DOFs) and an incremental rotation vector (3 DOFs). */
struct RodBody {
  Eigen::Vector3d restCenter = Eigen::Vector3d::Zero();
  int dof = -1;            ///< centre DOFs dof..dof+2, rotation dof+3..dof+5
  std::vector<int> nodes;  ///< attached rod nodes
  std::vector<int> junctions;  ///< indices into RodModel::junctions() merged into this body
  double mass = 0.0;
  double inertia = 0.0;    ///< isotropic lumped rotary inertia
};

/** The rod of one input curve. */
struct RodCurve {
  int input = -1;  ///< index into RodNetworkInput::curves
  bool closed = false;
  double length = 0.0;
  std::vector<int> nodes;
  std::vector<int> edges;
};

/** One side of a bending-twisting element: a rod edge's material frame, or (body >= 0) the frame
 *  a junction body carries for that edge, equal to the edge's frame at rest. */
struct FrameSide {
  int edge = -1;
  int body = -1;
};

/** Bending and twisting between two consecutive frames a -> b (Bergou et al. 2008) over the
 *  Voronoi length; rest curvature and rest twist make the rest state stress free. */
struct BendTwistElement {
  FrameSide a, b;
  double length = 0.0;
  Eigen::Vector2d restCurvature = Eigen::Vector2d::Zero();
  double restTwist = 0.0;
};

/** Discrete elastic rods with rigid junction bodies, built from a RodNetworkInput (section 5.1).
 *  Units mm, N, MPa, tonnes and seconds. DOFs: free node positions, one twist per edge, six per
 *  body; rotations and twists are increments from the current state, so the energy's Hessian is
 *  exact wherever it is taken. */
class RodModel {
public:
  /** Validates the input (InputError), fuses contacts, merges junction sites that fall on the
   *  same node, finds the components and builds the chosen one. */
  static RodModel build(const RodNetworkInput& input, const RodModelOptions& options = {});

  int dofCount() const { return dofCount_; }
  const std::vector<RodNode>& nodes() const { return nodes_; }
  const std::vector<RodEdge>& edges() const { return edges_; }
  const std::vector<RodBody>& bodies() const { return bodies_; }
  const std::vector<RodCurve>& curves() const { return curves_; }
  const std::vector<BendTwistElement>& bendTwistElements() const { return bendTwist_; }
  const std::vector<RodComponent>& components() const { return components_; }
  /** All junctions considered: the input's first, then those from fused contacts. */
  const std::vector<Junction>& junctions() const { return junctions_; }
  int explicitJunctionCount() const { return explicitJunctions_; }

  double stretchStiffness() const { return ea_; }   ///< EA, N
  double bendingStiffness() const { return ei_; }   ///< EI, N mm^2
  double twistStiffness() const { return gj_; }     ///< GJ, N mm^2
  double rodRadius() const { return radius_; }
  double segmentLength() const { return segmentLength_; }
  const RodMaterial& material() const { return material_; }

  /** Lumped mass per DOF (t for positions, t mm^2 for rotations and twists), all positive. */
  Eigen::VectorXd lumpedMass() const;
  /** Rod curve index of input curve c, or -1 when that curve is not modelled. */
  int curveOfInput(int c) const;
  /** Arc-length distance between two nodes along their common curve (shorter way round on a
   *  closed curve); infinite for nodes of different curves. */
  double arcDistance(int nodeA, int nodeB) const;

private:
  friend struct RodModelBuilder;
  int dofCount_ = 0;
  std::vector<RodNode> nodes_;
  std::vector<RodEdge> edges_;
  std::vector<RodBody> bodies_;
  std::vector<RodCurve> curves_;
  std::vector<BendTwistElement> bendTwist_;
  std::vector<RodComponent> components_;
  std::vector<Junction> junctions_;
  std::vector<int> inputToCurve_;
  int explicitJunctions_ = 0;
  double ea_ = 0, ei_ = 0, gj_ = 0, radius_ = 0, segmentLength_ = 0;
  RodMaterial material_;
};

}  // namespace cw::core
