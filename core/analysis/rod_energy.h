#pragma once
#include "core/analysis/rod_model.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <span>
#include <vector>

namespace cw::core {

/** A configuration of a RodModel: node positions, each edge's unit tangent and material
 *  director, and each body's centre and rotation. The model's DOF vector is an increment from
 *  such a state (see applyIncrement). */
struct RodState {
  std::vector<Eigen::Vector3d> positions;  ///< per node (attached nodes follow their body)
  std::vector<Eigen::Vector3d> tangents;   ///< per edge
  std::vector<Eigen::Vector3d> directors;  ///< per edge, first material director
  std::vector<Eigen::Vector3d> centers;    ///< per body
  std::vector<Eigen::Matrix3d> rotations;  ///< per body, from its rest orientation
};

/** The undeformed state: zero energy, zero gradient. */
RodState restState(const RodModel& model);

/** The state reached from `state` by the DOF increment `delta`: positions and centres move by
 *  their entries, bodies turn by the Cayley rotation of theirs, edge frames follow their new
 *  tangent by parallel transport and turn by their twist. */
RodState applyIncrement(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta);

/** An external load at a node: a force (N); a moment (N mm) only at a node attached to a junction
 *  body, where it acts on the body. Dead loads: the force keeps its direction. */
struct NodalLoad {
  int node = -1;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

/** Whether to sum the elastic energies, or none of them: rodPotential is then only the loads'
 *  potential (a load case's part of the potential at rest, whose elastic part is shared). */
enum class RodTerms { All, None };

/** Elastic energy (N mm) of state (+) delta (delta empty means zero). When gradient or hessian
 *  are given they receive the exact derivatives with respect to delta (the Hessian in full, both
 *  triangles). */
double rodEnergy(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta,
                 Eigen::VectorXd* gradient = nullptr, Eigen::SparseMatrix<double>* hessian = nullptr,
                 RodTerms terms = RodTerms::All);

/** Total potential: elastic energy minus the work of the loads (measured from `state`). Throws
 *  InputError for a load at an unknown node or a moment at a free node. */
double rodPotential(const RodModel& model, const RodState& state, const Eigen::VectorXd& delta,
                    std::span<const NodalLoad> loads, Eigen::VectorXd* gradient = nullptr,
                    Eigen::SparseMatrix<double>* hessian = nullptr, RodTerms terms = RodTerms::All);

/** A Gauss-Newton tangent of rodPotential at `state`: the exact Hessian of the stretching terms
 *  and the loads, and J^T C J for bending and twisting, with J the Jacobian of each element's
 *  material curvatures and twist and C their stiffnesses. The terms left out are the strains'
 *  second derivatives times the strains' change from rest: it equals the exact Hessian at rest
 *  and stays close to it under small strains (however far the rods turn), at about a tenth of
 *  its cost (the cost of a gradient and the stretching terms' Hessian). Full, both triangles. */
void rodGaussNewtonHessian(const RodModel& model, const RodState& state, std::span<const NodalLoad> loads,
                           Eigen::SparseMatrix<double>& hessian);

/** Linearised displacement of every node for a DOF vector taken at the rest state:
 *  free nodes their own entries, attached nodes dp + dw x offset. */
std::vector<Eigen::Vector3d> nodeDisplacements(const RodModel& model, const Eigen::VectorXd& dofs);

/** The six rigid motions at the rest state as DOF vectors (columns): translations along x, y, z
 *  and rotations about x, y, z through the centroid of the nodes. Their energy is zero. */
Eigen::MatrixXd rigidMotions(const RodModel& model);

}  // namespace cw::core
