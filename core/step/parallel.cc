#include "core/step/parallel.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace magfilt {

namespace {
// a waiting thread spins briefly on the flag (pause), then yields the core for up to
// kYieldNs, then sleeps on it (futex). a step's loops follow each other within
// microseconds and a futex wake-up costs 20-100 us on a virtual machine, so an idle
// machine keeps its workers awake through a step; yielding hands the core to any other
// runnable thread, so a busy machine loses nothing to the wait.
constexpr int kSpin = 64;
constexpr int64_t kYieldNs = 300000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

inline int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// waits until `a` differs from `old` (spin, yield, then block).
inline uint32_t wait_change(const std::atomic<uint32_t>& a, uint32_t old) {
  for (int k = 0; k < kSpin; ++k) {
    const uint32_t v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    cpu_relax();
  }
  const int64_t until = now_ns() + kYieldNs;
  uint32_t v;
  while ((v = a.load(std::memory_order_acquire)) == old) {
    if (now_ns() > until) break;
    std::this_thread::yield();
  }
  while ((v = a.load(std::memory_order_acquire)) == old) a.wait(old, std::memory_order_acquire);
  return v;
}
}  // namespace

void wait_at_least(const std::atomic<uint32_t>& a, uint32_t value) {
  uint32_t v = a.load(std::memory_order_acquire);
  while (v < value) v = wait_change(a, v);
}

void BalancedSplit::prepare(int n, int parts, const int* w) {
  parts = std::clamp(parts, 1, kMaxParts);
  if (n == n_ && parts == parts_) return;
  n_ = n;
  parts_ = parts;
  for (int p = 0; p <= parts; ++p) {
    if (!w || w[n] == 0) {
      b_[p] = static_cast<int>(static_cast<int64_t>(n) * p / parts);
      continue;
    }
    const auto target = static_cast<int>(static_cast<int64_t>(w[n]) * p / parts);
    b_[p] = p == parts ? n : static_cast<int>(std::lower_bound(w, w + n, target) - w);
  }
  for (int p = 0; p < parts; ++p) t_[p] = 0;
}

void BalancedSplit::rebalance() {
  double total = 0;
  for (int p = 0; p < parts_; ++p) total += t_[p];
  if (parts_ <= 1 || !(total > 0)) return;
  // the cost of an item taken constant within a part (its time over its items): the
  // boundary k where the cumulated cost reaches k / parts of the total, half way from the old
  int next[kMaxParts + 1];
  next[0] = 0;
  next[parts_] = n_;
  int p = 0;
  double before = 0;  // cost of the parts before p
  for (int k = 1; k < parts_; ++k) {
    const double target = total * k / parts_;
    while (p < parts_ - 1 && before + t_[p] < target) before += t_[p++];
    const int len = b_[p + 1] - b_[p];
    const double per_item = len > 0 ? t_[p] / len : 0;
    double ideal = b_[p + 1];
    if (per_item > 0) ideal = b_[p] + std::min<double>(len, (target - before) / per_item);
    next[k] = static_cast<int>(0.5 * (b_[k] + ideal));
  }
  for (int k = 1; k < parts_; ++k) b_[k] = std::clamp(next[k], b_[k - 1], n_);
}

ThreadPool::ThreadPool(int threads)
    : threads_(std::max(1, threads)),
      slots_(threads_),
      chunk_slots_(kMaxChunks),
      tokens_(threads_) {
  workers_.reserve(threads_ - 1);
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { worker(w); });
}

ThreadPool::~ThreadPool() {
  stop_ = true;
  gen_.fetch_add(1, std::memory_order_release);
  gen_.notify_all();
  for (auto& t : workers_) t.join();
}

int ThreadPool::chunks_for(int n, int min_per_chunk) const {
  if (threads_ <= 1 || n <= 0) return 1;
  return std::clamp(n / std::max(1, min_per_chunk), 1,
                    std::min(kMaxChunks, kChunksPerThread * threads_));
}

int ThreadPool::parts_for(int n, int min_per_part) const {
  if (threads_ <= 1 || n <= 0) return 1;
  return std::clamp(n / std::max(1, min_per_part), 1, threads_);
}

void ThreadPool::run_part(Fn fn, void* ctx, int n, int parts, int part) {
  // static partition: the same ranges for the same (n, parts) on every call
  const int begin = static_cast<int>(static_cast<int64_t>(n) * part / parts);
  const int end = static_cast<int>(static_cast<int64_t>(n) * (part + 1) / parts);
  fn(ctx, part, begin, end);
}

void ThreadPool::take_chunks(int self) {
  for (int k = 0; k < threads_; ++k) {
    std::atomic<uint64_t>& token = tokens_[(self + k) % threads_].v;
    for (;;) {
      const uint64_t t = token.fetch_add(1, std::memory_order_acq_rel);
      const auto chunk = static_cast<uint32_t>(t & 0xffffu);
      const auto end = static_cast<uint32_t>((t >> 16) & 0xffffu);
      const auto chunks = static_cast<uint32_t>((t >> 32) & 0xffffu);
      if (chunk >= end) break;
      // the job cannot finish while this chunk is held: its descriptor is stable
      run_part(fn_, ctx_, n_, static_cast<int>(chunks), static_cast<int>(chunk));
      if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == chunks) finished_.notify_one();
    }
  }
}

void ThreadPool::dispatch_chunks(Fn fn, void* ctx, int n, int chunks) {
  fn_ = fn;
  ctx_ = ctx;
  n_ = n;
  finished_.store(0, std::memory_order_relaxed);
  const uint32_t g = gen_.load(std::memory_order_relaxed) + 1;
  // thread u's share: chunks [u C / T, (u + 1) C / T)
  for (int u = 0; u < threads_; ++u) {
    const auto lo = static_cast<uint64_t>(chunks * u / threads_);
    const auto hi = static_cast<uint64_t>(chunks * (u + 1) / threads_);
    tokens_[u].v.store((static_cast<uint64_t>(g & 0xffffu) << 48) |
                           (static_cast<uint64_t>(chunks) << 32) | (hi << 16) | lo,
                       std::memory_order_release);
  }
  gen_.store(g, std::memory_order_release);
  gen_.notify_all();
  take_chunks(0);
  // the workers still running a chunk finish it; the others may not even have woken up
  const auto target = static_cast<uint32_t>(chunks);
  uint32_t d = finished_.load(std::memory_order_acquire);
  while (d != target) d = wait_change(finished_, d);
}

void ThreadPool::worker(int self) {
  uint32_t seen = 0;
  for (;;) {
    seen = wait_change(gen_, seen);
    if (stop_) return;
    take_chunks(self);
  }
}

}  // namespace magfilt
