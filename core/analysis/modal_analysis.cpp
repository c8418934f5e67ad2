#include "core/analysis/modal_analysis.h"

#include "core/analysis/rod_energy.h"
#include "core/util/input_error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace cw::core {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

struct Cancelled {};

/** Eigenvalues below this fraction of the stiffness scale are zero: rigid motions come out near
 *  1e-16 of it, the softest physical modes of slender networks near 1e-9. */
constexpr double kZero = 1e-12;

/** y = P (K~ - sigma I)^-1 P x with P the projector off the rigid motions (when given). The
 *  rigid motions are an invariant subspace (the null space) of K~, so P commutes with the
 *  inverse and the operator's eigenpairs are those of the deformation modes, plus zeros. */
class ShiftInvert {
public:
  using Scalar = double;
  ShiftInvert(const SparseMatrix& k, const Eigen::MatrixXd* rigid, const AnalysisProgress& progress, int expected)
      : k_(k), rigid_(rigid), progress_(progress), expected_(expected) {}
  Eigen::Index rows() const { return k_.rows(); }
  Eigen::Index cols() const { return k_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix id(k_.rows(), k_.cols());
    id.setIdentity();
    ldlt_.compute(k_ - sigma * id);
    if (ldlt_.info() != Eigen::Success) throw std::runtime_error("modal analysis: factorisation failed");
  }
  void perform_op(const double* in, double* out) const {
    if (progress_ && !progress_(0.35 + 0.6 * (1.0 - std::exp(-double(++calls_) / expected_)))) throw Cancelled{};
    Eigen::Map<const Eigen::VectorXd> x(in, rows());
    Eigen::Map<Eigen::VectorXd> y(out, rows());
    if (!rigid_) {
      y = ldlt_.solve(x);
      return;
    }
    const Eigen::MatrixXd& q = *rigid_;
    Eigen::VectorXd w = ldlt_.solve(Eigen::VectorXd(x - q * (q.transpose() * x)));
    y = w - q * (q.transpose() * w);
  }

private:
  const SparseMatrix& k_;
  const Eigen::MatrixXd* rigid_;
  const AnalysisProgress& progress_;
  int expected_;
  mutable int calls_ = 0;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
};

struct Pairs {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;  // in the scaled coordinates y = M^1/2 u
};

void sortAscending(Pairs& p) {
  std::vector<int> order(p.values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p.values[a] < p.values[b]; });
  Pairs s{Eigen::VectorXd(p.values.size()), Eigen::MatrixXd(p.vectors.rows(), p.vectors.cols())};
  for (std::size_t i = 0; i < order.size(); ++i) {
    s.values[i] = p.values[order[i]];
    s.vectors.col(i) = p.vectors.col(order[i]);
  }
  p = std::move(s);
}

}  // namespace

Eigen::VectorXd ModalAnalysis::frequencies() const {
  return eigenvalues.array().max(0.0).sqrt() / (2.0 * M_PI);
}

std::optional<ModalAnalysis> computeModes(const RodModel& model, const ModalOptions& options,
                                          const AnalysisProgress& progress) {
  if (options.modeCount < 1) throw InputError("the number of modes must be at least 1");
  const auto report = [&](double f) {
    if (progress && !progress(f)) throw Cancelled{};
  };
  try {
    report(0.0);
    const int n = model.dofCount();
    SparseMatrix k;
    rodEnergy(model, restState(model), {}, nullptr, &k);
    report(0.15);
    const Eigen::VectorXd mass = model.lumpedMass();
    const Eigen::VectorXd sqrtMass = mass.array().sqrt();
    const Eigen::VectorXd inv = sqrtMass.cwiseInverse();
    const SparseMatrix kt = inv.asDiagonal() * k * inv.asDiagonal();

    ModalAnalysis out;
    out.stiffnessScale = kt.diagonal().mean();
    const double maxDiag = kt.diagonal().maxCoeff();
    // M-orthonormal rigid motions, in scaled coordinates.
    const Eigen::MatrixXd rigid = sqrtMass.asDiagonal() * rigidMotions(model);
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(rigid).householderQ() * Eigen::MatrixXd::Identity(n, 6);
    const Eigen::MatrixXd kq = kt * q;
    out.rigidResidual = kq.colwise().norm().maxCoeff() / maxDiag;
    // A model whose rigid motions cost energy is broken, not a bad design.
    if (!(out.rigidResidual < 1e-8)) throw std::logic_error("modal analysis: rigid motions are not free of energy");
    const Eigen::MatrixXd kr = q.transpose() * kq;
    out.rigidEigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (kr + kr.transpose())).eigenvalues();

    const bool detect = options.rigidModes == RigidModeHandling::Detect;
    const int wanted = std::min(options.modeCount, n - 6);
    if (wanted < 1) throw InputError("the model has too few degrees of freedom for a modal analysis");
    const int nev = detect ? std::min(wanted + 6, n - 1) : wanted;
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    const bool dense = options.solver == EigenSolverKind::Dense ||
                       (options.solver == EigenSolverKind::Automatic && n < 2 * ncv + 6);
    out.dense = dense;
    out.shift = -1e-10 * out.stiffnessScale;

    Pairs pairs;
    if (dense) {
      const Eigen::MatrixXd kd(kt);
      if (detect) {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(kd);
        pairs = {eig.eigenvalues().head(nev), eig.eigenvectors().leftCols(nev)};
      } else {
        // Deformations live in the orthogonal complement of the rigid motions.
        const Eigen::MatrixXd z =
            (Eigen::HouseholderQR<Eigen::MatrixXd>(rigid).householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - 6);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(z.transpose() * kd * z);
        pairs = {eig.eigenvalues().head(nev), z * eig.eigenvectors().leftCols(nev)};
      }
      report(0.95);
    } else {
      ShiftInvert op(kt, detect ? nullptr : &q, progress, 3 * ncv);
      Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, nev, ncv, out.shift);
      report(0.35);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, options.maxIterations, options.tolerance);
      if (eigs.info() != Spectra::CompInfo::Successful)
        throw std::runtime_error("modal analysis: the eigensolver did not converge");
      out.iterations = static_cast<int>(eigs.num_iterations());
      out.operations = static_cast<int>(eigs.num_operations());
      pairs = {eigs.eigenvalues(), eigs.eigenvectors()};
    }
    sortAscending(pairs);

    if (detect) {
      // Rigid modes: the zero cluster's part that lies in the span of the rigid motions.
      int cluster = 0;
      while (cluster < pairs.values.size() && pairs.values[cluster] < kZero * out.stiffnessScale) ++cluster;
      const Eigen::MatrixXd yc = pairs.vectors.leftCols(cluster);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(q.transpose() * yc, Eigen::ComputeFullV);
      int rigidCount = 0;
      for (int i = 0; i < svd.singularValues().size(); ++i) rigidCount += svd.singularValues()[i] > 1.0 - 1e-6;
      out.rigidModesExcluded = rigidCount;
      out.rigidEigenvalues = pairs.values.head(rigidCount);
      // What is left of the cluster (a mechanism) stays, as the combinations off the rigid span.
      Pairs kept;
      const int rest = static_cast<int>(pairs.values.size()) - cluster;
      const int mech = cluster - rigidCount;
      kept.values.resize(mech + rest);
      kept.vectors.resize(n, mech + rest);
      if (mech > 0) {
        const Eigen::MatrixXd v = yc * svd.matrixV().rightCols(mech);
        for (int i = 0; i < mech; ++i) {
          kept.vectors.col(i) = v.col(i).normalized();
          kept.values[i] = kept.vectors.col(i).dot(kt * kept.vectors.col(i));
        }
      }
      kept.values.tail(rest) = pairs.values.tail(rest);
      kept.vectors.rightCols(rest) = pairs.vectors.rightCols(rest);
      kept.values.conservativeResize(std::min<Eigen::Index>(wanted, kept.values.size()));
      kept.vectors.conservativeResize(n, kept.values.size());
      pairs = std::move(kept);
    } else {
      out.rigidModesExcluded = 6;
    }

    out.eigenvalues = pairs.values;
    out.modes.resize(n, pairs.values.size());
    double totalMass = 0.0;
    for (const RodNode& node : model.nodes()) totalMass += node.mass;
    for (int i = 0; i < pairs.values.size(); ++i) {
      out.mechanismCount += pairs.values[i] < kZero * out.stiffnessScale;
      Eigen::VectorXd u = inv.cwiseProduct(pairs.vectors.col(i));
      const std::vector<Eigen::Vector3d> d = nodeDisplacements(model, u);
      double ms = 0.0;
      for (std::size_t j = 0; j < d.size(); ++j) ms += model.nodes()[j].mass * d[j].squaredNorm();
      // Pure twist modes of straight rods move no node; those are scaled by their M-norm.
      const double all = u.dot(mass.cwiseProduct(u));
      u /= std::sqrt((ms > 1e-12 * all ? ms : all) / totalMass);
      Eigen::Index at;
      u.cwiseAbs().maxCoeff(&at);
      if (u[at] < 0) u = -u;
      out.modes.col(i) = u;
    }
    report(1.0);
    return out;
  } catch (const Cancelled&) {
    return std::nullopt;
  }
}

}  // namespace cw::core
