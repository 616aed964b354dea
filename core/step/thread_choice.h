// thread_choice.h: whether a run steps on its pool or on the calling thread alone, chosen
// as the run goes. a step gives the same bits either way (state.h, parallel.h), so a run
// may switch at any step. every keep window (on the pool 1 s, doubling to 8 s while the
// choice holds; on one thread 0.25 s, where a probe costs nothing) the run steps alone for a few
// steps (3-9, over at least 20 ms) and counts, at each of them, the other runnable threads of the
// machine (Linux: /proc/loadavg). the pool is used while the median count leaves a core free for
// each of its threads; else one thread, because a worker that another process deschedules holds
// every barrier of a step up, and a run on a busy machine would be slower on its pool than alone.
#pragma once

#include <cstdint>
#include <functional>

namespace magfilt {

class ThreadPool;

// the runnable threads of the machine other than the caller's; -1 when unknown.
int other_runnable_threads();

class ThreadChoice {
 public:
  static constexpr int kProbeSteps = 9;
  // cores: the cores the run may use (its share of the machine); others: the count of
  // other runnable threads (other_runnable_threads, replaceable in tests); keep_s: the
  // first keep window [s].
  ThreadChoice(ThreadPool* pool, int cores, std::function<int()> others = other_runnable_threads,
               double keep_s = 1.0);

  // the pool for the next step (nullptr: the calling thread alone); now_s: a monotonic
  // wall clock [s].
  ThreadPool* next(double now_s);

  int64_t pool_steps() const { return pool_steps_; }
  int64_t steps() const { return steps_; }
  int choices() const { return choices_; }

 private:
  ThreadPool* pool_;
  int cores_, threads_;
  std::function<int()> others_;
  double keep0_s_, keep_s_;
  bool probing_ = true, use_pool_ = false, started_ = false;
  int probe_n_ = 0, counts_[kProbeSteps] = {};
  double keep_t0_ = 0, probe_t0_ = 0;
  int64_t pool_steps_ = 0, steps_ = 0;
  int choices_ = 0;
};

}  // namespace magfilt
