#pragma once
// Limited-memory BFGS whose initial inverse Hessian is a fixed factorised stiffness. Internal to
// core/analysis (the static solver's first iterations of every load step).
#include <Eigen/Core>

#include <deque>

namespace cw::core {

/** Quasi-Newton directions -B^-1 g, where B starts as the factorised matrix K (a fixed
 *  stiffness, here the rest stiffness) and learns from the last few steps by BFGS updates.
 *  Near a state whose tangent differs little from K, as under the small loads of probing, it
 *  converges in a few gradients where modified Newton on K alone stalls and needs the exact
 *  tangent (figures in docs/benchmarks.md).
 *  `Factor` has `Eigen::VectorXd solve(const Eigen::VectorXd&) const` (an Eigen LDLT). */
template <class Factor>
class RestQuasiNewton {
public:
  /** Secant pairs kept: more remember more curvature but cost two dot products each. */
  static constexpr std::size_t kPairs = 8;

  explicit RestQuasiNewton(const Factor& k) : k_(&k) {}

  /** Starts afresh from another factorised matrix, forgetting what was learnt. */
  void restart(const Factor& k) {
    k_ = &k;
    pairs_.clear();
  }

  /** The step -B^-1 g, by the two-loop recursion. A descent direction whenever K is positive
   *  definite, since only pairs with positive curvature are kept. */
  Eigen::VectorXd direction(const Eigen::VectorXd& gradient) const {
    Eigen::VectorXd q = -gradient;
    double alpha[kPairs];
    for (std::size_t i = pairs_.size(); i-- > 0;) {
      alpha[i] = pairs_[i].rho * pairs_[i].s.dot(q);
      q -= alpha[i] * pairs_[i].y;
    }
    Eigen::VectorXd r = k_->solve(q);
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      const double beta = pairs_[i].rho * pairs_[i].y.dot(r);
      r += (alpha[i] - beta) * pairs_[i].s;
    }
    return r;
  }

  /** Learns from a step s that changed the gradient by y; pairs without positive curvature
   *  (s . y <= 0, past a limit point) would break the update and are skipped. */
  void update(Eigen::VectorXd s, Eigen::VectorXd y) {
    const double sy = s.dot(y);
    if (!(sy > 0.0)) return;
    if (pairs_.size() == kPairs) pairs_.pop_front();
    pairs_.push_back({std::move(s), std::move(y), 1.0 / sy});
  }

private:
  struct Pair {
    Eigen::VectorXd s, y;
    double rho = 0.0;
  };
  const Factor* k_;
  std::deque<Pair> pairs_;
};

}  // namespace cw::core
