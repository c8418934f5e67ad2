#pragma once
#include "core/solver/energies/energies.h"

namespace cw::core::energy {

/** Derivatives in x of a function of y, where each 3-vector y_a = sum_i C[a][i] x_i. Written
 *  block by block: Eigen would hand these small but not tiny products to its general matrix
 *  kernel, which costs more than the arithmetic. */
template <int NY, int NX>
void pullBack(const Eigen::Matrix<double, 3 * NY, 1>& gy, const Eigen::Matrix<double, 3 * NY, 3 * NY>& Hy,
              const double (&C)[NY][NX], Derivatives<3 * NX>* d) {
  Eigen::Matrix<double, 3 * NY, 3 * NX> HC = Eigen::Matrix<double, 3 * NY, 3 * NX>::Zero();
  for (int i = 0; i < NX; ++i) {
    Eigen::Vector3d gi = Eigen::Vector3d::Zero();
    for (int a = 0; a < NY; ++a)
      if (C[a][i] != 0) {
        gi += C[a][i] * gy.template segment<3>(3 * a);
        for (int r = 0; r < NY; ++r) HC.template block<3, 3>(3 * r, 3 * i) += C[a][i] * Hy.template block<3, 3>(3 * r, 3 * a);
      }
    d->gradient.template segment<3>(3 * i) = gi;
  }
  for (int i = 0; i < NX; ++i)
    for (int j = 0; j < NX; ++j) {
      Eigen::Matrix3d b = Eigen::Matrix3d::Zero();
      for (int a = 0; a < NY; ++a)
        if (C[a][i] != 0) b += C[a][i] * HC.template block<3, 3>(3 * a, 3 * j);
      d->hessian.template block<3, 3>(3 * i, 3 * j) = b;
    }
}

}  // namespace cw::core::energy
