#include "core/analysis/probe.h"

#include "core/util/input_error.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_set>

namespace cw::core {

std::vector<int> probeLocations(const RodModel& model, const std::vector<int>& supports, int count,
                                const Eigen::Vector3d& up) {
  const std::unordered_set<int> held(supports.begin(), supports.end());
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(model.nodes().size()); ++i)
    if (model.nodes()[i].body < 0 && !held.count(i)) candidates.push_back(i);
  std::vector<int> chosen;
  if (candidates.empty() || count <= 0) return chosen;
  std::vector<double> dist(candidates.size(), std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t k = 1; k < candidates.size(); ++k)
    if (up.dot(model.nodes()[candidates[k]].rest) > up.dot(model.nodes()[candidates[next]].rest)) next = k;
  while (static_cast<int>(chosen.size()) < std::min<int>(count, static_cast<int>(candidates.size()))) {
    chosen.push_back(candidates[next]);
    const Eigen::Vector3d& x = model.nodes()[candidates[next]].rest;
    std::size_t far = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      dist[k] = std::min(dist[k], (model.nodes()[candidates[k]].rest - x).norm());
      if (dist[k] > dist[far]) far = k;
    }
    next = far;
  }
  return chosen;
}

namespace {

/** What every load case shares; solve() runs one of them from the rest state. */
struct LoadCases {
  const RodModel& model;
  const std::vector<VirtualEdge>& edges;
  const ProbeOptions& options;
  const StaticSolver& solver;
  const std::vector<int>& nodes;
  Eigen::Vector3d centroid;

  /** Load case k into `sample`; false when `progress` asked to stop. */
  bool solve(std::size_t k, StaticSolver::Workspace& workspace, const AnalysisProgress& progress,
             ProbeSample& sample) const {
    const RodNode& node = model.nodes()[nodes[k]];
    const Eigen::Vector3d outward =
        node.normal.squaredNorm() > 0 ? node.normal : Eigen::Vector3d((node.rest - centroid).normalized());
    sample = ProbeSample{};
    sample.node = nodes[k];
    sample.force = -options.force * outward;
    const std::vector<NodalLoad> loads{{sample.node, sample.force, Eigen::Vector3d::Zero()}};
    const auto sol = solver.solve(loads, options.statics, progress, workspace);
    if (!sol) return false;
    sample.converged = sol->converged;
    sample.iterations = sol->iterations;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double strain = std::abs(edgeStrain(edges[e], sol->state));
      if (strain > sample.peak) {
        sample.peak = strain;
        sample.peakEdge = static_cast<int>(e);
      }
    }
    return true;
  }
};

/** Hands out load cases to workers in sample order; keeps what the calling thread needs to
 *  report progress for all of them and to stop them. */
class Schedule {
public:
  Schedule(std::size_t cases, int workers, const AnalysisProgress& progress)
      : cases_(cases), credit_(static_cast<std::size_t>(workers)), progress_(progress) {}

  /** The next load case to solve, or false when there is none left or probing stops. */
  bool take(std::size_t& k) {
    if (stop_.load()) return false;
    k = next_.fetch_add(1);
    return k < cases_;
  }

  /** A worker's progress: `credit` load cases done (fractions for the one in flight). Worker 0
   *  is the calling thread: it reports to `progress`. False when probing stops. */
  bool report(int worker, double credit) {
    std::atomic<double>& c = credit_[static_cast<std::size_t>(worker)];
    if (credit > c.load(std::memory_order_relaxed)) c.store(credit, std::memory_order_relaxed);
    if (worker == 0) reportOnCaller();
    return !stop_.load();
  }

  /** A worker finished its load case number `credit`: records it without reporting, and wakes
   *  the calling thread if it is waiting. */
  void finished(int worker, double credit) {
    credit_[static_cast<std::size_t>(worker)].store(credit, std::memory_order_relaxed);
    wake_.notify_one();
  }

  void fail(std::size_t k, std::exception_ptr e) {
    {
      const std::lock_guard lock(mutex_);
      if (!error_ || k < errorCase_) {
        error_ = std::move(e);
        errorCase_ = k;
      }
    }
    stop_.store(true);
  }

  void stop() { stop_.store(true); }
  bool cancelled() const { return cancelled_; }
  std::exception_ptr error() const { return error_; }

  /** A worker other than the calling thread has stopped working. */
  void leave() {
    {
      const std::lock_guard lock(mutex_);
      ++left_;
    }
    wake_.notify_one();
  }

  /** On the calling thread, after its own share: reports progress until `others` workers have
   *  left. */
  void waitForOthers(int others) {
    std::unique_lock lock(mutex_);
    while (left_ < others) {
      wake_.wait_for(lock, std::chrono::milliseconds(10));
      if (left_ == others) break;
      lock.unlock();
      reportOnCaller();
      lock.lock();
    }
  }

private:
  void reportOnCaller() {
    if (!progress_ || cancelled_) return;
    double done = 0.0;
    for (const std::atomic<double>& c : credit_) done += c.load(std::memory_order_relaxed);
    reported_ = std::max(reported_, std::min(1.0, done / static_cast<double>(cases_)));
    if (!progress_(reported_)) {
      cancelled_ = true;
      stop_.store(true);
    }
  }

  const std::size_t cases_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::vector<std::atomic<double>> credit_;
  const AnalysisProgress& progress_;
  double reported_ = 0.0;   // calling thread only
  bool cancelled_ = false;  // calling thread only
  std::mutex mutex_;
  std::condition_variable wake_;
  int left_ = 0;
  std::exception_ptr error_;
  std::size_t errorCase_ = 0;
};

/** Solves load cases as `schedule` hands them out until none is left or probing stops. */
void work(const LoadCases& cases, Schedule& schedule, int worker, std::vector<ProbeSample>& samples) {
  std::size_t k = 0;
  try {
    StaticSolver::Workspace workspace;  // one per thread, reused by all its load cases
    double done = 0.0;
    const AnalysisProgress inner = [&](double f) { return schedule.report(worker, done + f); };
    while (schedule.take(k)) {
      if (!schedule.report(worker, done) || !cases.solve(k, workspace, inner, samples[k])) return;
      done += 1.0;
      schedule.finished(worker, done);
    }
  } catch (...) {
    schedule.fail(k, std::current_exception());
  }
}

}  // namespace

int hardwareThreadCount() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::optional<ProbeResult> probeNetwork(const RodModel& model, const std::vector<VirtualEdge>& edges,
                                        const ProbeOptions& options, const AnalysisProgress& progress) {
  if (options.loadCount < 1) throw InputError("probing needs at least one load");
  if (!(std::isfinite(options.force) && options.force > 0)) throw InputError("the probing force must be positive");
  if (options.threads < 1) {
    std::ostringstream msg;
    msg << "probing needs at least one thread, not " << options.threads;
    throw InputError(msg.str());
  }
  ProbeResult result;
  result.supports = options.supports.empty() ? defaultSupports(model, options.up, options.supportFraction)
                                             : options.supports;
  const StaticSolver solver(model, result.supports);
  const std::vector<int> nodes = probeLocations(model, result.supports, options.loadCount, options.up);

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const RodNode& n : model.nodes()) centroid += n.rest;
  centroid /= static_cast<double>(model.nodes().size());
  const LoadCases cases{model, edges, options, solver, nodes, centroid};

  std::vector<ProbeSample> samples(nodes.size());
  const int workers = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(options.threads),
                                                              std::max<std::size_t>(nodes.size(), 1)));
  Schedule schedule(nodes.size(), workers, progress);
  if (!nodes.empty()) {
    std::vector<std::thread> threads;
    struct Joiner {  // stops and joins the other workers however this scope is left
      Schedule& schedule;
      std::vector<std::thread>& threads;
      ~Joiner() {
        schedule.stop();
        for (std::thread& t : threads) t.join();
      }
    } joiner{schedule, threads};
    if (workers > 1) Eigen::initParallel();
    for (int w = 1; w < workers; ++w)
      threads.emplace_back([&cases, &schedule, &samples, w] {
        work(cases, schedule, w, samples);
        schedule.leave();
      });
    work(cases, schedule, 0, samples);
    schedule.waitForOthers(workers - 1);
  }
  if (schedule.error()) std::rethrow_exception(schedule.error());
  if (schedule.cancelled()) return std::nullopt;

  for (const ProbeSample& sample : samples) {
    result.unconverged += !sample.converged;
    result.averagePeak += sample.peak;
    if (sample.peak > result.peak) {
      result.peak = sample.peak;
      result.peakSample = static_cast<int>(result.samples.size());
    }
    result.samples.push_back(sample);
  }
  if (!result.samples.empty()) result.averagePeak /= static_cast<double>(result.samples.size());
  if (progress && !progress(1.0)) return std::nullopt;
  return result;
}

}  // namespace cw::core
