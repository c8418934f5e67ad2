// Finite-difference checks of every energy of section 3 on 3D positions (and n, s, t where they
// enter): gradients against central differences of the value, Hessians against central
// differences of the analytic gradient, at random configurations.
#include "core/solver/energies/energies.h"
#include "core/solver/energies/segment_distance.h"

#include <functional>
#include <gtest/gtest.h>
#include <random>

using namespace cw::core::energy;
using Eigen::Vector3d;

namespace {

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

template <int N>
struct Fd {
  double gradientError = 0, hessianError = 0;
};

// Relative errors ||fd - exact|| / ||exact|| of gradient and Hessian; h relative to the scale.
template <int N>
Fd<N> check(const std::function<double(const Vec<N>&, Derivatives<N>*)>& f, const Vec<N>& x, double h) {
  Derivatives<N> d;
  f(x, &d);
  Vec<N> g;
  Eigen::Matrix<double, N, N> H;
  for (int i = 0; i < N; ++i) {
    Vec<N> xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = (f(xp, nullptr) - f(xm, nullptr)) / (2 * h);
    Derivatives<N> dp, dm;
    f(xp, &dp);
    f(xm, &dm);
    H.col(i) = (dp.gradient - dm.gradient) / (2 * h);
  }
  Fd<N> r;
  r.gradientError = (g - d.gradient).norm() / std::max(d.gradient.norm(), 1e-300);
  r.hessianError = (H - d.hessian).norm() / std::max(d.hessian.norm(), 1e-300);
  // The exact Hessian must be symmetric.
  EXPECT_LT((d.hessian - d.hessian.transpose()).norm(), 1e-12 * std::max(1.0, d.hessian.norm()));
  return r;
}

Vector3d seg(const Eigen::VectorXd& x, int i) { return x.segment<3>(3 * i); }

std::mt19937 rng(20160601);
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
Vector3d randomPoint(double r = 1.0) { return Vector3d(uniform(-r, r), uniform(-r, r), uniform(-r, r)); }

constexpr int kTrials = 60;
constexpr double kTol = 1e-6;

}  // namespace

TEST(SolverEnergies, BendingGradientAndHessianMatchFiniteDifferences) {
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec<12> x;
    // A gently turning polyline (turning angle well below pi) and a unit-ish normal.
    const Vector3d x0 = randomPoint(), t = randomPoint().normalized();
    x << x0, x0 + 0.3 * t + 0.1 * randomPoint(), x0 + 0.6 * t + 0.2 * randomPoint(), randomPoint().normalized();
    const double restKappa = uniform(-1, 1), restLength = uniform(0.1, 1), mu = uniform(1, 10);
    auto f = [&](const Vec<12>& y, Derivatives<12>* d) {
      return bending(seg(y, 0), seg(y, 1), seg(y, 2), seg(y, 3), restKappa, restLength, mu, d);
    };
    const auto r = check<12>(f, x, 1e-6);
    EXPECT_LT(r.gradientError, kTol) << "trial " << trial;
    EXPECT_LT(r.hessianError, kTol) << "trial " << trial;
  }
}

TEST(SolverEnergies, BendingMeasuresTheTurningAngleAboutTheNormal) {
  // Planar polyline turning by phi counter-clockwise about +z: kappa . n = 2 tan(phi / 2).
  for (double phi : {0.1, 0.7, 1.5, -0.4}) {
    const Vector3d x0(-1, 0, 0), x1(0, 0, 0), x2(std::cos(phi), std::sin(phi), 0);
    EXPECT_NEAR(projectedCurvature(x0, x1, x2, Vector3d::UnitZ()), 2 * std::tan(phi / 2), 1e-14);
    // Energy vanishes at the rest curvature, is scale invariant and blind to the normal part.
    EXPECT_NEAR(bending(x0, x1, x2, Vector3d::UnitZ(), 2 * std::tan(phi / 2), 0.5, 5.0, nullptr), 0.0, 1e-24);
    EXPECT_NEAR(bending(3 * x0, 3 * x1, 3 * x2, Vector3d::UnitZ(), 0.0, 0.5, 5.0, nullptr),
                bending(x0, x1, x2, Vector3d::UnitZ(), 0.0, 0.5, 5.0, nullptr), 1e-12);
    EXPECT_NEAR(projectedCurvature(x0, x1, x2, Vector3d::UnitY()), 0.0, 1e-14);
  }
}

TEST(SolverEnergies, StretchingGradientAndHessianMatchFiniteDifferences) {
  for (int trial = 0; trial < kTrials; ++trial) {
    Vec<7> x;
    x << randomPoint(), randomPoint(), uniform(0.2, 3);
    const double L = uniform(0.1, 1), mu = uniform(1, 1000);
    auto f = [&](const Vec<7>& y, Derivatives<7>* d) { return stretching(seg(y, 0), seg(y, 1), y(6), L, mu, d); };
    const auto r = check<7>(f, x, 1e-6);
    EXPECT_LT(r.gradientError, kTol);
    EXPECT_LT(r.hessianError, kTol);
  }
  // Zero exactly at |e| = s L, positive otherwise.
  EXPECT_EQ(stretching(Vector3d::Zero(), Vector3d(0, 0.6, 0), 2.0, 0.3, 1000, nullptr), 0.0);
  EXPECT_NEAR(stretching(Vector3d::Zero(), Vector3d(0, 0.7, 0), 2.0, 0.3, 1000, nullptr),
              1000 * 0.01 / (2 * 0.6), 1e-12);
  EXPECT_TRUE(std::isinf(stretching(Vector3d::Zero(), Vector3d::UnitX(), -1.0, 0.3, 1000, nullptr)));
}

TEST(SolverEnergies, BarrierFunctionIsTheTruncatedLogOfEquation5) {
  const double dMin = 0.1, dMax = 0.5, mu = 2.0;
  for (double dist : {0.12, 0.2, 0.3, 0.45}) {
    const double x = (dist - dMin) / (dMax - dMin);
    const BarrierValue b = barrierOfDistance(dist, dMin, dMax, mu);
    EXPECT_NEAR(b.value, mu * (-std::log(x) - 0.5 * x * x + 2 * x - 1.5), 1e-14);
    const double h = 1e-6;
    EXPECT_NEAR(b.first, (barrierOfDistance(dist + h, dMin, dMax, mu).value - barrierOfDistance(dist - h, dMin, dMax, mu).value) / (2 * h),
                1e-6 * std::abs(b.first));
    EXPECT_NEAR(b.second, (barrierOfDistance(dist + h, dMin, dMax, mu).first - barrierOfDistance(dist - h, dMin, dMax, mu).first) / (2 * h),
                1e-6 * std::abs(b.second));
  }
  // C2 truncation at d_max, infinite at d_min.
  const BarrierValue atMax = barrierOfDistance(dMax - 1e-9, dMin, dMax, mu);
  EXPECT_NEAR(atMax.value, 0.0, 1e-12);
  EXPECT_NEAR(atMax.first, 0.0, 1e-7);
  EXPECT_NEAR(atMax.second, 0.0, 1e-6);
  EXPECT_EQ(barrierOfDistance(0.6, dMin, dMax, mu).value, 0.0);
  EXPECT_TRUE(std::isinf(barrierOfDistance(dMin, dMin, dMax, mu).value));
}

TEST(SolverEnergies, SegmentDistanceAgreesWithDenseSampling) {
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d p0 = randomPoint(), p1 = randomPoint(), q0 = randomPoint(), q1 = randomPoint();
    double best = INFINITY;
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const Vector3d p = p0 + (p1 - p0) * (double(i) / n);
      // Exact point-segment distance for the inner minimisation.
      const Vector3d e = q1 - q0;
      const double t = std::clamp((p - q0).dot(e) / e.dot(e), 0.0, 1.0);
      best = std::min(best, (p - q0 - t * e).squaredNorm());
    }
    const double exact = segmentDistanceSquared(p0, p1, q0, q1, nullptr);
    EXPECT_LE(exact, best + 1e-15);
    EXPECT_GT(std::sqrt(exact), std::sqrt(best) - 2.0 * (p1 - p0).norm() / n);
  }
}

TEST(SolverEnergies, BarrierGradientAndHessianMatchFiniteDifferencesInEveryCase) {
  const double dMin = 0.05, dMax = 0.6, mu = 1.0, h = 1e-7;
  int counts[3] = {0, 0, 0};
  int trial = 0;
  while ((counts[0] < 20 || counts[1] < 20 || counts[2] < 20) && trial < 100000) {
    ++trial;
    Vec<12> x;
    x << randomPoint(), randomPoint(), randomPoint(), randomPoint();
    // Shrink edges so that all three cases come up.
    const double shrink = uniform(0.05, 1.0);
    x.segment<3>(3) = x.segment<3>(0) + shrink * (x.segment<3>(3) - x.segment<3>(0));
    x.segment<3>(9) = x.segment<3>(6) + uniform(0.05, 1.0) * (x.segment<3>(9) - x.segment<3>(6));
    DistanceCase which;
    const double dist = std::sqrt(segmentDistanceSquared(seg(x, 0), seg(x, 1), seg(x, 2), seg(x, 3), nullptr, &which));
    if (dist < dMin + 0.02 || dist > dMax - 0.02) continue;
    // Only where the energy is smooth: the case must not change within the stencil.
    bool sameCase = true;
    for (int i = 0; i < 12 && sameCase; ++i)
      for (double sgn : {-1.0, 1.0}) {
        Vec<12> y = x;
        y(i) += sgn * 10 * h;
        DistanceCase w;
        segmentDistanceSquared(seg(y, 0), seg(y, 1), seg(y, 2), seg(y, 3), nullptr, &w);
        sameCase = sameCase && w == which;
      }
    if (!sameCase) continue;
    const int c = static_cast<int>(which);
    if (counts[c] >= 20) continue;
    ++counts[c];
    auto f = [&](const Vec<12>& y, Derivatives<12>* d) {
      return barrier(seg(y, 0), seg(y, 1), seg(y, 2), seg(y, 3), dMin, dMax, mu, d);
    };
    const auto r = check<12>(f, x, h);
    EXPECT_LT(r.gradientError, kTol) << "case " << c;
    EXPECT_LT(r.hessianError, kTol) << "case " << c;
    // The squared distance itself, separately (the barrier's chain rule could hide errors).
    auto g = [&](const Vec<12>& y, Derivatives<12>* d) {
      return segmentDistanceSquared(seg(y, 0), seg(y, 1), seg(y, 2), seg(y, 3), d);
    };
    const auto rd = check<12>(g, x, h);
    EXPECT_LT(rd.gradientError, kTol) << "case " << c;
    EXPECT_LT(rd.hessianError, kTol) << "case " << c;
  }
  EXPECT_EQ(counts[0], 20);
  EXPECT_EQ(counts[1], 20);
  EXPECT_EQ(counts[2], 20);
}

TEST(SolverEnergies, ContactGradientAndHessianMatchFiniteDifferences) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const double La = uniform(0.1, 1), Lb = uniform(0.1, 1), mu = uniform(1, 1e7);
    const double ta0 = uniform(0, 3), tb0 = uniform(0, 3);  // edge start parameters
    Vec<14> x;
    x << randomPoint(), randomPoint(), randomPoint(), randomPoint(), ta0 + uniform(0, La), tb0 + uniform(0, Lb);
    auto f = [&](const Vec<14>& y, Derivatives<14>* d) {
      return contact(seg(y, 0), seg(y, 1), (y(12) - ta0) / La, La, seg(y, 2), seg(y, 3), (y(13) - tb0) / Lb, Lb, mu, d);
    };
    const auto r = check<14>(f, x, 1e-6);
    EXPECT_LT(r.gradientError, kTol);
    EXPECT_LT(r.hessianError, kTol);
  }
}

TEST(SolverEnergies, TangentAngleGradientAndHessianMatchFiniteDifferences) {
  int done = 0;
  while (done < kTrials) {
    Vec<12> x;
    x << randomPoint(), randomPoint(), randomPoint(), randomPoint();
    const double theta = angleBetween(seg(x, 1) - seg(x, 0), seg(x, 3) - seg(x, 2));
    if (theta < 0.05 || theta > M_PI - 0.05) continue;  // the angle has a cone point at 0 and pi
    ++done;
    const double alpha = uniform(0, M_PI), mu = uniform(1, 100);
    auto f = [&](const Vec<12>& y, Derivatives<12>* d) {
      return tangentAngle(seg(y, 0), seg(y, 1), seg(y, 2), seg(y, 3), alpha, mu, d);
    };
    const auto r = check<12>(f, x, 1e-6);
    EXPECT_LT(r.gradientError, kTol);
    EXPECT_LT(r.hessianError, kTol);
  }
  EXPECT_NEAR(angleBetween(Vector3d(1, 0, 0), Vector3d(std::cos(2.0), std::sin(2.0), 0)), 2.0, 1e-15);
}

TEST(SolverEnergies, PullAndScaleGradientAndHessianMatchFiniteDifferences) {
  for (int trial = 0; trial < kTrials; ++trial) {
    const Vector3d target = randomPoint();
    const double w = uniform(0, 1), mu = uniform(1, 1000);
    Vec<6> x;
    x << randomPoint(), randomPoint();
    auto f = [&](const Vec<6>& y, Derivatives<6>* d) { return pull(seg(y, 0), seg(y, 1), w, target, mu, d); };
    const auto r = check<6>(f, x, 1e-6);
    EXPECT_LT(r.gradientError, kTol);
    EXPECT_LT(r.hessianError, kTol);
    const double st = uniform(0.1, 2);
    Vec<1> s;
    s << uniform(0.1, 2);
    auto g = [&](const Vec<1>& y, Derivatives<1>* d) { return scaleTarget(y(0), st, mu, d); };
    const auto rs = check<1>(g, s, 1e-6);
    EXPECT_LT(rs.gradientError, kTol);
    EXPECT_LT(rs.hessianError, kTol);
  }
}
