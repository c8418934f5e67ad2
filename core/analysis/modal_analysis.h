#pragma once
#include "core/analysis/rod_model.h"

#include <Eigen/Core>
#include <optional>

namespace cw::core {

/** How the six rigid-body modes of a free network are kept out of the result. */
enum class RigidModeHandling {
  /** The rigid motions (known in closed form) are projected out of the shift-invert operator, so
   *  the eigensolver only ever sees deformations. */
  Project,
  /** Solve for n + 6 modes and drop those that are rigid: eigenvalue at zero and eigenvector in
   *  the span of the rigid motions (a cross-check of Project). */
  Detect,
};

enum class EigenSolverKind {
  Automatic,  ///< dense for small models, else sparse
  Sparse,     ///< Spectra SymEigsShiftSolver on a sparse LDLT factorisation
  Dense,      ///< Eigen's dense symmetric solver (small models, tests)
};

struct ModalOptions {
  int modeCount = 20;
  RigidModeHandling rigidModes = RigidModeHandling::Project;
  EigenSolverKind solver = EigenSolverKind::Automatic;
  double tolerance = 1e-10;  ///< Spectra's relative convergence tolerance
  int maxIterations = 1000;  ///< Spectra restarts
};

/** The lowest deformation modes of a free rod network. The generalised problem K u = lambda M u
 *  is solved, with K the exact Hessian at rest and M the lumped (diagonal) mass, so each
 *  eigenvalue is an angular frequency squared, lambda = omega^2 in 1/s^2. (It is solved in the
 *  standard form M^-1/2 K M^-1/2 y = lambda y, u = M^-1/2 y, with a shift slightly below zero.) */
struct ModalAnalysis {
  Eigen::VectorXd eigenvalues;  ///< ascending, deformation modes only, 1/s^2
  /** One column per eigenvalue: a DOF vector scaled so that the mass-weighted RMS displacement
   *  of the nodes is 1 mm; the sign makes its largest entry positive. */
  Eigen::MatrixXd modes;
  int rigidModesExcluded = 0;       ///< 6 for a connected free network
  /** Eigenvalues of K restricted to the rigid motions (Project) or the eigenvalues that were
   *  dropped as rigid (Detect); all near zero, 1/s^2. */
  Eigen::VectorXd rigidEigenvalues;
  /** max |K~ q| / max diag(K~) over the M-orthonormal rigid motions q: zero up to rounding. */
  double rigidResidual = 0.0;
  /** Deformation modes with an eigenvalue at zero (below 1e-12 of the stiffness scale): parts
   *  that can move without deforming anything, e.g. a free hinge. */
  int mechanismCount = 0;
  double stiffnessScale = 0.0;  ///< mean diagonal of M^-1/2 K M^-1/2, 1/s^2
  double shift = 0.0;           ///< sigma, 1/s^2
  int iterations = 0, operations = 0;
  bool dense = false;

  /** Natural frequencies in Hz, sqrt(lambda) / (2 pi). */
  Eigen::VectorXd frequencies() const;
};

/** Computes the modeCount lowest deformation modes (fewer when the model has fewer DOFs).
 *  std::nullopt when `progress` asks to stop. Throws InputError for modeCount < 1, and
 *  std::runtime_error when the eigensolver fails to converge. */
std::optional<ModalAnalysis> computeModes(const RodModel& model, const ModalOptions& options = {},
                                          const AnalysisProgress& progress = {});

}  // namespace cw::core
