#include "core/step/thread_choice.h"

#include <algorithm>
#include <cstdio>

#include "core/step/parallel.h"

namespace magfilt {

int other_runnable_threads() {
  // /proc/loadavg: "0.52 0.58 0.59 2/467 12345"; the 4th field is runnable/total, the
  // reading thread itself among the runnable
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return -1;
  double a, b, c;
  int running = 0, total = 0;
  const int got = std::fscanf(f, "%lf %lf %lf %d/%d", &a, &b, &c, &running, &total);
  std::fclose(f);
  return got == 5 ? std::max(0, running - 1) : -1;
}

ThreadChoice::ThreadChoice(ThreadPool* pool, int cores, std::function<int()> others, double keep_s)
    : pool_(pool),
      cores_(std::max(1, cores)),
      threads_(pool ? pool->threads() : 1),
      others_(std::move(others)),
      keep0_s_(keep_s),
      keep_s_(keep_s) {}

ThreadPool* ThreadChoice::next(double now_s) {
  if (!pool_) return nullptr;
  ++steps_;
  if (probing_) {
    // the probe steps run alone: this thread is the run's only runnable one. at most
    // kProbeSteps of them, and at least 3 over 20 ms (a large scene's steps are long)
    if (probe_n_ == 0) probe_t0_ = now_s;
    counts_[probe_n_++] = others_ ? others_() : -1;
    if (probe_n_ < kProbeSteps && (probe_n_ < 3 || now_s - probe_t0_ < 0.02)) return nullptr;
    std::sort(counts_, counts_ + probe_n_);
    const int others = counts_[probe_n_ / 2];  // the median
    // unknown (-1): the pool, as requested
    const bool pool = others + threads_ <= cores_;
    // on one thread a probe costs nothing (its steps run alone anyway): every quarter of
    // the first window, so that a core that frees up is used soon
    keep_s_ = !pool                             ? 0.25 * keep0_s_
              : (started_ && pool == use_pool_) ? std::min(2 * keep_s_, 8 * keep0_s_)
                                                : keep0_s_;
    started_ = true;
    use_pool_ = pool;
    ++choices_;
    probing_ = false;
    probe_n_ = 0;
    keep_t0_ = now_s;
  } else if (now_s - keep_t0_ >= keep_s_) {
    probing_ = true;
    probe_t0_ = now_s;
    counts_[probe_n_++] = others_ ? others_() : -1;
    return nullptr;
  }
  if (use_pool_) ++pool_steps_;
  return use_pool_ ? pool_ : nullptr;
}

}  // namespace magfilt
