#include "tests/benchmarks/packed_hessian.h"

#include "core/solver/pack_sphere.h"

#include <cmath>
#include <map>
#include <vector>

namespace cw::bench {

using namespace cw::core;

namespace {
constexpr int kPackingSteps = 500;  // the paper's whole run: the packed state
constexpr double kDiagonalMargin = 1.0;
}  // namespace

const Eigen::SparseMatrix<double>& packedHessian(int curves) {
  static std::map<int, Eigen::SparseMatrix<double>> cache;
  if (auto it = cache.find(curves); it != cache.end()) return it->second;
  PackSphereOptions o;
  o.curves = curves;
  const PackSphereSetup set = makePackSphere(o);
  std::vector<int> all(curves);
  for (int i = 0; i < curves; ++i) all[i] = i;
  NetworkSolver solver(*set.surface, set.network, all);
  solver.run(kPackingSteps);
  const Network& net = solver.network();
  NetworkEnergy E(net, all);
  const NetworkState s = E.stateOf(net);
  std::vector<SurfaceEval> evals(s.points.size());
  set.surface->evaluate(s.points, evals);
  std::vector<VertexFrame> frames;
  std::vector<Eigen::Vector3d> x;
  for (const SurfaceEval& e : evals) frames.push_back(makeVertexFrame(e)), x.push_back(e.x);
  const PairExemptions exempt = E.exemptions(net, s, x, {});
  const std::vector<EdgePair> pairs = findEdgePairs(E.edges(), x, x, 0.5 * net.parameters().dMax, {}, exempt);
  HessianAssembler A;
  A.begin(E.layout(), frames, HessianModel::SpringsGaussNewton);
  E.evaluate(net, s, frames, pairs, &A);
  A.finish();
  Eigen::SparseMatrix<double> lower = A.lower();
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  Eigen::VectorXd rowSum = Eigen::VectorXd::Zero(full.cols());
  for (int c = 0; c < full.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(full, c); it; ++it) rowSum(it.row()) += std::abs(it.value());
  for (int c = 0; c < lower.outerSize(); ++c) lower.coeffRef(c, c) += rowSum(c) + kDiagonalMargin;
  lower.makeCompressed();
  return cache.emplace(curves, std::move(lower)).first->second;
}

}  // namespace cw::bench
