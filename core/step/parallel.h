// parallel.h: a small persistent thread pool. the caller owns it (step(model, state,
// pool), api.cc makes one per run) and its thread takes part in every loop; threads - 1
// workers wait for work between calls, spinning briefly, then blocking (no pure spin:
// a busy machine gets the cores back). two ways to split [0, n):
//   for_ranges: a fixed static partition into contiguous ranges, one per part;
//   for_chunks: fixed chunks; each thread first runs its own contiguous share of them
//     (the same share at every call, so a thread's particles stay in its core's cache),
//     then takes what is left of the others' (a descheduled worker does not hold the
//     others up; its chunks go to the running threads).
// a loop whose every item writes only its own outputs gives bit-identical results for
// any thread count with either. dispatching a call allocates nothing.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace magfilt {

// below this many items per part a loop runs serial: the wake-up of the workers
// (~10 us) would cost more than the work.
inline constexpr int kMinItemsPerThread = 64;

// one cache line per part for per-thread reductions (no false sharing).
struct alignas(64) PartSlot {
  double value = 0;
};

// a partition of [0, n) into contiguous parts, one per thread, for a loop whose result does
// not depend on where its parts meet (the pair rows, pair_loop.h): after each call the
// boundaries move half way toward equal times of the parts, from the time each part took
// (a settled bed costs more per particle than the suspension above it, and the cores of a
// virtual machine need not run at one speed). the boundaries change no result.
class BalancedSplit {
 public:
  static constexpr int kMaxParts = 64;
  // parts for n items; reset (to equal shares of the weight prefix sums w[0..n], or of the
  // items without) when n or the part count changed
  void prepare(int n, int parts, const int* w = nullptr);
  int parts() const { return parts_; }
  int begin(int p) const { return b_[p]; }
  int end(int p) const { return b_[p + 1]; }
  // the time part p took [s] (by the thread that ran it)
  void record(int p, double seconds) { t_[p] = seconds; }
  // the boundaries after the parts' recorded times
  void rebalance();

 private:
  int n_ = -1, parts_ = 0;
  int b_[kMaxParts + 1] = {};
  double t_[kMaxParts] = {};
};

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }
  // how many parts the last for_ranges() used (1 = serial), for tests.
  int last_parts() const { return last_parts_; }
  // one reduction slot per part (threads() of them), owned by the pool.
  PartSlot* slots() { return slots_.data(); }

  // number of parts for n items: min(threads, n / min_per_part), at least 1.
  int parts_for(int n, int min_per_part = kMinItemsPerThread) const;

  // calls f(part, begin, end) for the static partition of [0, n) into parts_for(n) ranges,
  // part p = [p n / P, (p + 1) n / P), each on one thread; returns when all parts are
  // done. f must not throw.
  template <class F>
  void for_ranges(int n, F& f, int min_per_part = kMinItemsPerThread) {
    const int parts = parts_for(n, min_per_part);
    last_parts_ = parts;
    if (parts <= 1) {
      f(0, 0, n);
      return;
    }
    dispatch_chunks(&call<F>, &f, n, parts);
  }

  // number of chunks for n items: kChunksPerThread per thread, at least min_per_chunk
  // items each; 1 = serial. at most kMaxChunks (the reduction slots).
  static constexpr int kChunksPerThread = 6, kMaxChunks = 256;
  int chunks_for(int n, int min_per_chunk = kMinItemsPerThread) const;
  // calls f(chunk, begin, end) for chunk c = [c n / C, (c + 1) n / C), C = chunks_for(n),
  // each exactly once, on any thread; returns when all are done. f must not throw.
  template <class F>
  void for_chunks(int n, F& f, int min_per_chunk = kMinItemsPerThread) {
    const int chunks = chunks_for(n, min_per_chunk);
    last_parts_ = chunks > 1 ? std::min(threads_, chunks) : 1;
    if (chunks <= 1) {
      f(0, 0, n);
      return;
    }
    dispatch_chunks(&call<F>, &f, n, chunks);
  }
  // one reduction slot per chunk (kMaxChunks of them).
  PartSlot* chunk_slots() { return chunk_slots_.data(); }
  // the pair rows' partition over the threads, kept from call to call
  BalancedSplit& row_split() { return row_split_; }

 private:
  using Fn = void (*)(void*, int, int, int);
  template <class F>
  static void call(void* ctx, int part, int begin, int end) {
    (*static_cast<F*>(ctx))(part, begin, end);
  }
  void dispatch_chunks(Fn fn, void* ctx, int n, int chunks);
  // claims and runs chunks of the current chunk job until none is left: its own share
  // first, then the other threads'
  void take_chunks(int self);
  void worker(int self);
  static void run_part(Fn fn, void* ctx, int n, int parts, int part);

  int threads_ = 1;
  int last_parts_ = 1;
  std::vector<std::thread> workers_;
  std::vector<PartSlot> slots_;
  std::vector<PartSlot> chunk_slots_;
  BalancedSplit row_split_;
  // the job of the current generation (written before gen_ is bumped)
  Fn fn_ = nullptr;
  void* ctx_ = nullptr;
  int n_ = 0;
  bool stop_ = false;
  // chunk jobs: one claim token per thread over its share of the chunks (generation <<
  // 48 | chunks << 32 | end of the share << 16 | next chunk) and the count of finished
  // chunks. the chunk count travels in the token, so a late worker never reads the
  // descriptor of a job it holds no chunk of.
  struct alignas(64) Token {
    std::atomic<uint64_t> v{0};
  };
  std::vector<Token> tokens_;
  alignas(64) std::atomic<uint32_t> finished_{0};
  alignas(64) std::atomic<uint32_t> gen_{0};
};

// c++ (returns the old value): atomic when other threads may add to c at once (a count or a
// cursor of a bucket fill), else a plain increment.
inline int bump(int& c, bool shared) {
  return shared ? __atomic_fetch_add(&c, 1, __ATOMIC_RELAXED) : c++;
}

// waits until a holds at least `value` (spinning briefly, then yielding, then blocking, as
// the pool's workers wait); the writer raises it with a release store and notify_all().
void wait_at_least(const std::atomic<uint32_t>& a, uint32_t value);

// f(begin, end) over [0, n): in chunks on the pool, or at once on this thread without one.
template <class F>
void for_particles(ThreadPool* pool, int n, F&& f) {
  if (!pool) {
    f(0, n);
    return;
  }
  auto body = [&](int, int begin, int end) { f(begin, end); };
  pool->for_chunks(n, body);
}

}  // namespace magfilt
