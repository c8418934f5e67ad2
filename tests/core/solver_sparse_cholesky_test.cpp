// The supernodal Cholesky against Eigen's simplicial LDLT on sparse symmetric matrices shaped
// like the solver's (rings of 2 x 2 blocks coupled at random), positive definite or not; its
// parallel factorisation against the serial one; the work pool it runs on.
#include "core/solver/supernodal_cholesky.h"
#include "core/solver/work_pool.h"
#include "core/util/input_error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>

using cw::core::SupernodalCholesky;
using cw::core::WorkPool;

namespace {

// Lower triangle of B^T B + shift I for a sparse B with ring and random couplings: symmetric
// positive definite for shift > 0, indefinite for a negative shift below the smallest eigenvalue.
Eigen::SparseMatrix<double> ringMatrix(int rings, int ringSize, int couplings, double shift, unsigned seed,
                                       int blockSize = 2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> any(0, rings * ringSize - 1);
  const int n = blockSize * rings * ringSize;
  std::vector<Eigen::Triplet<double>> t;
  int row = 0;
  auto link = [&](int a, int b) {  // a row of B touching the DOFs of vertices a and b
    for (int k = 0; k < blockSize; ++k) {
      t.emplace_back(row, blockSize * a + k, u(rng));
      t.emplace_back(row, blockSize * b + k, u(rng));
    }
    ++row;
  };
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < ringSize; ++i) {
      link(r * ringSize + i, r * ringSize + (i + 1) % ringSize);
      link(r * ringSize + i, r * ringSize + (i + 2) % ringSize);
    }
  for (int c = 0; c < couplings; ++c) link(any(rng), any(rng));
  Eigen::SparseMatrix<double> B(row, n);
  B.setFromTriplets(t.begin(), t.end());
  Eigen::SparseMatrix<double> I(n, n);
  I.setIdentity();
  Eigen::SparseMatrix<double> A = Eigen::SparseMatrix<double>(B.transpose() * B) + shift * I;
  Eigen::SparseMatrix<double> lower = A.triangularView<Eigen::Lower>();
  lower.makeCompressed();
  return lower;
}

}  // namespace

TEST(SupernodalCholesky, SolvesLikeEigensLdlt) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const Eigen::SparseMatrix<double> lower = ringMatrix(12, 39, 200 * seed, 0.1, seed);
    SupernodalCholesky chol;
    chol.analyze(lower);
    ASSERT_TRUE(chol.factorize(lower.valuePtr()));
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ref(lower);
    ASSERT_EQ(ref.info(), Eigen::Success);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd b(lower.rows());
    for (int i = 0; i < b.size(); ++i) b(i) = u(rng);
    const Eigen::VectorXd x = chol.solve(b), xr = ref.solve(b);
    const Eigen::SparseMatrix<double> A = lower.selfadjointView<Eigen::Lower>();
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm()) << "seed " << seed;
    EXPECT_LT((x - xr).norm(), 1e-8 * xr.norm()) << "seed " << seed;
    // The same pattern again with other values, as the solver does.
    Eigen::SparseMatrix<double> scaled = lower;
    for (int k = 0; k < scaled.nonZeros(); ++k) scaled.valuePtr()[k] *= 2.0;
    ASSERT_TRUE(chol.factorize(scaled.valuePtr()));
    EXPECT_LT((chol.solve(b) - 0.5 * x).norm(), 1e-9 * x.norm());
  }
}

TEST(SupernodalCholesky, SolvesMatricesWithoutBlockStructure) {
  // Blocks of 1 and 3 DOFs per vertex: the analysis finds what runs of columns share a pattern.
  for (int block : {1, 3}) {
    const Eigen::SparseMatrix<double> lower = ringMatrix(6, 21, 150, 0.1, 11u + block, block);
    SupernodalCholesky chol;
    chol.analyze(lower);
    ASSERT_TRUE(chol.factorize(lower.valuePtr()));
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(lower.rows(), -1.0, 2.0);
    const Eigen::SparseMatrix<double> A = lower.selfadjointView<Eigen::Lower>();
    EXPECT_LT((A * chol.solve(b) - b).norm(), 1e-10 * b.norm()) << "block " << block;
  }
}

TEST(SupernodalCholesky, ParallelFactorisationEqualsSerial) {
  // Loosely coupled rings, like the circles of pack-sphere: independent subtrees to split;
  // with many couplings (seed 5) also big supernodes at the top that both threads work on.
  for (int threads : {2, 3, 4, 8}) {
  WorkPool pool(threads);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::SparseMatrix<double> lower = ringMatrix(24, 39, seed < 5 ? 15 * seed : 800, 0.1, seed);
    SupernodalCholesky chol;
    chol.analyze(lower);
    EXPECT_GE(chol.parallelParts(), 2) << "seed " << seed;
    if (seed < 5) { EXPECT_LT(chol.serialShare(), 0.5) << "seed " << seed; }
    if (seed == 5) { EXPECT_GT(chol.splitSupernodes(), 0); }
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(lower.rows(), -1.0, 2.0);
    ASSERT_TRUE(chol.factorize(lower.valuePtr()));
    const Eigen::VectorXd serial = chol.solve(b);
    for (int repeat = 0; repeat < 5; ++repeat) {
      ASSERT_TRUE(chol.factorize(lower.valuePtr(), &pool));
      const Eigen::VectorXd parallel = chol.solve(b, &pool);
      // The split is fixed by the analysis, so the operations are the same: equal, not close.
      ASSERT_LE((parallel - serial).norm(), 1e-12 * serial.norm()) << "seed " << seed;
      ASSERT_EQ(parallel, serial) << "seed " << seed;
    }
    const Eigen::SparseMatrix<double> A = lower.selfadjointView<Eigen::Lower>();
    EXPECT_LT((A * serial - b).norm(), 1e-10 * b.norm());
    // An indefinite matrix with the same pattern fails in parallel too, and the next good one works.
    Eigen::SparseMatrix<double> bad = lower;
    for (int c = 0; c < bad.outerSize(); c += 97) bad.coeffRef(c, c) = -1.0;
    EXPECT_FALSE(chol.factorize(bad.valuePtr(), &pool));
    ASSERT_TRUE(chol.factorize(lower.valuePtr(), &pool));
    EXPECT_EQ(chol.solve(b), serial);
  }
  }
}

TEST(WorkPool, RunsEveryTaskOnceAndWaitsForAll) {
  for (int threads : {2, 3, 4, 8}) {
  SCOPED_TRACE(threads);
  WorkPool pool(threads);
  EXPECT_TRUE(pool.parallel());
  EXPECT_EQ(pool.threads(), threads);
  std::vector<std::atomic<int>> hits(64);
  long expected = 0;
  for (int run = 0; run < 5000; ++run) {
    const int count = run % 9;
    std::atomic<long> sum{0};
    pool.run(count, [&](int i) {
      hits[i].fetch_add(1, std::memory_order_relaxed);
      sum.fetch_add(i + 1, std::memory_order_relaxed);
    });
    ASSERT_EQ(sum.load(), long(count) * (count + 1) / 2) << "run " << run;  // all done on return
    expected += count;
  }
  long total = 0;
  for (auto& h : hits) total += h.load();
  EXPECT_EQ(total, expected);
  // Tasks long enough for the helper to take some (a few microseconds each).
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> onHelper{0}, longRan{0};
  for (int run = 0; run < 2000; ++run)
    pool.run(8, [&](int) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(3);
      while (std::chrono::steady_clock::now() < until) {
      }
      longRan.fetch_add(1);
      if (std::this_thread::get_id() != caller) onHelper.fetch_add(1);
    });
  EXPECT_EQ(longRan.load(), 16000);
  if (std::thread::hardware_concurrency() > 1) { EXPECT_GT(onHelper.load(), 0); }
  }
  WorkPool serial(1);
  EXPECT_FALSE(serial.parallel());
  int ran = 0;
  serial.run(5, [&](int) { ++ran; });
  EXPECT_EQ(ran, 5);
  auto once = [&] { ++ran; };
  serial.startAsync(once);
  serial.waitAsync();
  EXPECT_EQ(ran, 6);
}

TEST(WorkPool, AnAsyncTaskRunsOnceWhileLoopsGoOn) {
  // The analysis runs on a helper while the assembly's loops run: the caller then does them.
  for (int threads : {2, 3, 8}) {
  WorkPool pool(threads);
  for (int round = 0; round < 1000; ++round) {
    std::atomic<int> async{0}, tasks{0};
    auto task = [&] {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(round % 3 == 0 ? 20 : 0);
      while (std::chrono::steady_clock::now() < until) {
      }
      async.fetch_add(1);
    };
    pool.startAsync(task);
    for (int loop = 0; loop < round % 4; ++loop) pool.run(4, [&](int) { tasks.fetch_add(1); });
    ASSERT_EQ(tasks.load(), 4 * (round % 4));
    pool.waitAsync();
    ASSERT_EQ(async.load(), 1) << threads << " threads, round " << round;
  }
  }
}

TEST(WorkPool, IsDestroyedWhileAnAsyncTaskRunsWithoutWaitingForever) {
  // A solver may end with the next step's analysis still on the helper (started when its last
  // step was accepted). The helper finishes it and then has to see the stop, not sleep.
  for (int round = 0; round < 200; ++round) {
    std::atomic<bool> started{false};
    auto task = [&] {
      started.store(true);
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      while (std::chrono::steady_clock::now() < until) {
      }
    };
    {
      WorkPool pool(2);
      pool.startAsync(task);
      if (round % 2 == 0)
        while (!started.load()) std::this_thread::yield();  // destroyed while it runs
    }  // a hang here fails the test by its timeout
  }
}

TEST(WorkPool, ATaskThatThrowsReachesTheCallerAndThePoolGoesOn) {
  for (int threads : {1, 2, 3, 8}) {
    WorkPool pool(threads);
    for (int round = 0; round < 200; ++round) {
      std::atomic<int> ran{0};
      const int bad = round % 8;
      try {
        pool.run(8, [&](int i) {
          ran.fetch_add(1);
          if (i == bad) throw cw::core::InputError("task " + std::to_string(i) + " failed");
        });
        ADD_FAILURE() << "no exception in round " << round;
      } catch (const cw::core::InputError& e) {
        EXPECT_EQ(std::string(e.what()), "task " + std::to_string(bad) + " failed");
      }
      if (pool.parallel()) { EXPECT_EQ(ran.load(), 8); }  // the others still ran, and run() waited for them
      std::atomic<int> again{0};
      pool.run(4, [&](int) { again.fetch_add(1); });  // usable again, and no stale exception
      EXPECT_EQ(again.load(), 4);
      auto failing = [] { throw std::runtime_error("analysis failed"); };
      if (pool.parallel()) {
        pool.startAsync(failing);
        EXPECT_THROW(pool.waitAsync(), std::runtime_error);
      } else {
        EXPECT_THROW(pool.startAsync(failing), std::runtime_error);  // run at once, on the caller
      }
    }
  }
}

TEST(SupernodalCholesky, RefusesMatricesThatAreNotPositiveDefinite) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const Eigen::SparseMatrix<double> spd = ringMatrix(8, 39, 300, 0.0, seed);
    // Shift by minus a bit more than the smallest eigenvalue: indefinite, by a margin.
    Eigen::MatrixXd dense = Eigen::MatrixXd(Eigen::SparseMatrix<double>(spd.selfadjointView<Eigen::Lower>()));
    const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues()(0);
    const Eigen::SparseMatrix<double> indefinite = ringMatrix(8, 39, 300, -lowest - 0.05, seed);
    const Eigen::SparseMatrix<double> definite = ringMatrix(8, 39, 300, -lowest + 0.05, seed);
    SupernodalCholesky chol;
    chol.analyze(indefinite);
    EXPECT_FALSE(chol.factorize(indefinite.valuePtr()));
    EXPECT_TRUE(chol.factorize(definite.valuePtr()));
  }
}
