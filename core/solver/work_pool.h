#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <utility>
#include <vector>
#include <thread>
#include <type_traits>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace cw::core {

/** Helper threads for the network solver's data-parallel loops, and for one task at a time
 *  that overlaps them (startAsync: the pattern analysis during the assembly). run(count, task)
 *  calls task(i) for every i in [0, count) and returns when all have returned.
 *  The caller and the helpers take indices from one shared counter, so a helper that the OS has
 *  not scheduled (a busy machine) costs nothing: the caller runs what is left. How the work is
 *  split into tasks is up to the caller and must not depend on which thread runs a task; the
 *  results are then the same for any number of helpers.
 *
 *  Written by hand rather than with OpenMP or a task library: the solver needs a few short
 *  fork-joins per Newton step (about 10 to 1000 us each), where a thread started per loop
 *  (about 50 us) or a blocking wake-up on every loop would cost a good part of the gain. After
 *  a loop the helpers spin for a short while for the next one, then sleep. Measured against
 *  oneTBB (this class's interface over tbb::parallel_for and a task_group in a task arena, the
 *  same solver; BM_PackSphereStep on two threads, two rounds): 0.59-0.62 against 0.71-0.90 ms
 *  per step at 13 curves, 0.88-1.11 against 1.11-1.35 at 21, 2.1-3.1 against 2.7-3.3 at 37,
 *  and a tie at 83 (6.7-6.9 against 6.6-7.5) and 304 (24-25 against 25-29); bare fork-joins
 *  tie within 1 us (bench_work_pool). Kept for the small networks of interactive editing.
 *
 *  A task that throws does not take the program down: the other tasks still run, and run()
 *  (or waitAsync()) then rethrows the first exception on the caller's thread. One run at a time
 *  (the pool belongs to one solver). */
class WorkPool {
public:
  /** Every hardware thread: the caller and one helper per further thread. */
  static int hardwareThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

  /** `threads` threads in all, the caller's included (1: no helper); at most kMaxThreads. */
  explicit WorkPool(int threads = hardwareThreads()) {
    const int helpers = std::clamp(threads, 1, kMaxThreads) - 1;
    for (int h = 0; h < helpers; ++h) helpers_.emplace_back([this] { helperLoop(); });
  }
  ~WorkPool() {
    if (helpers_.empty()) return;
    stop_.store(true, std::memory_order_relaxed);
    publish(0, {});
    for (std::thread& h : helpers_) h.join();
  }
  WorkPool(bool) = delete;  // a thread count, not whether to have a helper
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  static constexpr int kMaxThreads = 64;
  bool parallel() const { return !helpers_.empty(); }
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  /** Starts task() on the helper and returns at once; waitAsync() returns when it has run (on
   *  the helper, or on the caller if the helper had not taken it yet). The task must live until
   *  then. run() may be called meanwhile: the caller then does the helper's share. */
  template <class F>
  void startAsync(F& task) {
    using Fn = std::remove_reference_t<F>;
    if (helpers_.empty()) {
      task();
      return;
    }
    asyncJob_ = {[](void* ctx, int, WorkPool* pool) noexcept { pool->guard([&] { (*static_cast<Fn*>(ctx))(); }); },
                 context(task)};
    async_.store(kAsyncWaiting, std::memory_order_release);
    ring();
  }
  void waitAsync() {
    if (helpers_.empty()) return;
    int expected = kAsyncWaiting;
    if (async_.compare_exchange_strong(expected, kAsyncRunning, std::memory_order_acq_rel)) {
      asyncJob_.fn(asyncJob_.ctx, 0, this);  // not taken yet: run it here
    } else {
      for (int spins = 0; async_.load(std::memory_order_acquire) != kAsyncDone; ++spins)
        if (spins < 4096) relax();
        else std::this_thread::yield();
    }
    async_.store(kAsyncIdle, std::memory_order_relaxed);
    rethrowKept();
  }

  template <class F>
  void run(int count, F&& task) {
    using Fn = std::remove_reference_t<F>;
    if (helpers_.empty() || count <= 1 || count > 0xffff) {
      for (int i = 0; i < count; ++i) task(i);
      return;
    }
    runJob(count, {[](void* ctx, int i, WorkPool* pool) noexcept { pool->guard([&] { (*static_cast<Fn*>(ctx))(i); }); },
                   context(task)});
    rethrowKept();
  }

private:
  struct Job {
    void (*fn)(void*, int, WorkPool*) = nullptr;
    void* ctx = nullptr;
  };

  /** Runs f, keeping the first exception any task throws for the caller. */
  template <class F>
  void guard(F&& f) noexcept {
    try {
      f();
    } catch (...) {
      std::lock_guard lock(errorMutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
  void rethrowKept() {
    std::exception_ptr e;
    {
      std::lock_guard lock(errorMutex_);
      e = std::exchange(error_, nullptr);
    }
    if (e) std::rethrow_exception(e);
  }
  // state_: generation (32 bits) | task count (16) | next unclaimed task (16).
  static std::uint32_t generation(std::uint64_t s) { return std::uint32_t(s >> 32); }
  template <class F>
  static void* context(F& task) {
    return const_cast<void*>(static_cast<const void*>(&task));
  }

  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#else
    std::this_thread::yield();
#endif
  }

  enum : int { kAsyncIdle, kAsyncWaiting, kAsyncRunning, kAsyncDone };

  // Wakes the helpers that sleep; after the work they are to see has been published.
  void ring() {
    bell_.fetch_add(1);
    bell_.notify_all();
  }

  void publish(int count, Job job) {
    const std::uint32_t g = ++generation_;
    jobs_[g & 1] = job;  // read by the helper only after it has claimed a task of generation g
    done_.store(0, std::memory_order_relaxed);
    state_.store(std::uint64_t(g) << 32 | std::uint64_t(count) << 16, std::memory_order_release);
    ring();
  }

  // Claims the next task of generation g; false when none is left (or g is over).
  bool claim(std::uint32_t g, int& index) {
    std::uint64_t s = state_.load(std::memory_order_acquire);
    for (;;) {
      if (generation(s) != g) return false;
      const int next = int(s & 0xffff), count = int((s >> 16) & 0xffff);
      if (next >= count) return false;
      if (state_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
        index = next;
        return true;
      }
    }
  }

  void runJob(int count, Job job) {
    publish(count, job);
    const std::uint32_t g = generation_;
    int index, mine = 0;
    while (claim(g, index)) {
      job.fn(job.ctx, index, this);
      ++mine;
    }
    // The helpers' tasks: they are running them now, so this wait is short.
    for (int spins = 0; done_.load(std::memory_order_acquire) != count - mine; ++spins)
      if (spins < 4096) relax();
      else std::this_thread::yield();
  }

  void helperLoop() {
    std::uint32_t seen = 0;
    // Stopping counts as work: the stop's generation may have been taken up already on the way
    // out of an async task, and the helper must not go back to sleep then.
    auto work = [&] {
      return stop_.load(std::memory_order_relaxed) || generation(state_.load(std::memory_order_acquire)) != seen ||
             async_.load(std::memory_order_acquire) == kAsyncWaiting;
    };
    for (;;) {
      if (!work()) {
        // Spin for the next loop of the same step, then sleep until the bell rings.
        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
        for (int spins = 0; !work(); ++spins) {
          relax();
          if ((spins & 63) == 63 && std::chrono::steady_clock::now() > until) break;
        }
        for (;;) {
          const std::uint32_t bell = bell_.load();
          if (work()) break;
          bell_.wait(bell);
        }
      }
      if (stop_.load(std::memory_order_relaxed)) return;
      int expected = kAsyncWaiting;
      if (async_.compare_exchange_strong(expected, kAsyncRunning, std::memory_order_acq_rel)) {
        asyncJob_.fn(asyncJob_.ctx, 0, this);
        async_.store(kAsyncDone, std::memory_order_release);
      }
      const std::uint32_t g = generation(state_.load(std::memory_order_acquire));
      if (g == seen) continue;
      seen = g;
      int index;
      while (claim(seen, index)) {
        const Job job = jobs_[seen & 1];
        job.fn(job.ctx, index, this);
        done_.fetch_add(1, std::memory_order_release);
      }
    }
  }

  std::atomic<std::uint32_t> bell_{0};
  std::atomic<int> async_{kAsyncIdle};
  Job asyncJob_;
  std::atomic<std::uint64_t> state_{0};
  std::atomic<int> done_{0};
  std::atomic<bool> stop_{false};
  std::uint32_t generation_ = 0;  // the caller's copy of the current generation
  Job jobs_[2];
  std::mutex errorMutex_;
  std::exception_ptr error_;  ///< the first exception a task threw, for the caller
  std::vector<std::thread> helpers_;
};

}  // namespace cw::core
