#pragma once
#include <Eigen/SparseCore>

namespace cw::bench {

/** The lower triangle of the Hessian of the pack-sphere network of `curves` circles after 500
 *  Newton steps (the solver's real pattern), plus a diagonal that makes it dominant, so that it
 *  is positive definite. Built once per size (the packing takes seconds), then cached. */
const Eigen::SparseMatrix<double>& packedHessian(int curves);

}  // namespace cw::bench
