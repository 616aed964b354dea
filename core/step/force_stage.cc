#include "core/step/force_stage.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "core/laws/contact.h"
#include "core/step/neighbor.h"
#include "core/step/pair_loop.h"
#include "core/step/parallel.h"
#include "core/terms/lists.h"

namespace magfilt {

Vec3 fluid_velocity(const Model& m, const FlowState& f, double z) {
  if (!m.on.flow || f.u == 0) return Vec3::Zero();
  // interstitial velocity u/eps inside the profiled bed, superficial u above it (docs/physics.md
  // §6.5)
  double eps = 1.0;
  if (f.profile_dz > 0 && z >= 0) {
    const auto k = static_cast<size_t>(z / f.profile_dz);
    if (k < f.porosity_profile.size()) eps = std::max(f.porosity_profile[k], 0.05);
  }
  return Vec3(0, 0, -f.u / eps);
}

namespace {

// contact of particle i with a flat wall (filter medium below, liquid surface above).
// same soft-sphere law as between particles (paper 3.2), wall at rest, m* = m_i, R* = a_i.
inline void wall_contact(const Model& m, State& s, int i, double overlap, const Vec3& n, Vec3* xi,
                         double dt, bool commit, Vec3& fi, Vec3& ti, double& max_overlap) {
  const double a = s.props.radius[i];
  Vec3 v_rel = s.v[i];
  if (m.on.rotation) v_rel += s.omega[i].cross(-a * n);
  const laws::ContactKinematics k{overlap, n, v_rel, s.props.mass[i], a};
  // tangential history exists only with friction (xi null without it)
  const laws::ContactForce c = laws::contact_force(m.contact, k, dt, xi, commit);
  fi += c.fn * n;
  if (xi) {
    fi += c.ft;
    if (m.on.rotation) ti += (-a * n).cross(c.ft);
  }
  max_overlap = std::max(max_overlap, overlap / (2 * a));
}

// per-particle terms of the subset T... (terms/lists.h BodyTerms), walls, and the held
// far dipole part on particles [begin, end): each i writes only its own f, torque and
// wall history, so ranges run on different threads (any partition, the same bits).
template <class Terms>
struct BodyRange;
template <class... T>
struct BodyRange<std::tuple<T...>> {
  template <class Subset, int>
  static constexpr void (*get())(const Model&, State&, double, bool, int, int, double&) {
    return &BodyRange<Subset>::run;
  }
  static void run(const Model& m, State& s, double dt, bool commit, int begin, int end,
                  double& max_overlap) {
    for (int i = begin; i < end; ++i) {
      Vec3 f = Vec3::Zero();
      ((f += T::force(m, s, i)), ...);
      s.f[i] = f;
    }
    // the torques reset, a group whose torques are all +0 left alone (State::torque_set)
    if (m.on.rotation)
      s.for_torque_groups(begin, end, [&](int b, int e) {
        for (int i = b; i < e; ++i) s.torque[i].setZero();
        std::fill(s.torque_set.begin() + b, s.torque_set.begin() + e, uint8_t{0});
      });
    // boundaries: filter medium at z = 0, liquid surface above (paper 3.2)
    // a tangential history is read where the particle touches its wall or its bit in
    // wall_touch says it may be nonzero (zeroed once the contact ends): the other
    // particles' histories are zero and not read
    const double top = s.flow.liquid_height;
    const bool hist = m.on.tangential;
    for (int i = begin; i < end; ++i) {
      Vec3 ti = Vec3::Zero();
      bool turned = false;  // a wall touched it: ti holds its torque
      const double a = s.props.radius[i];
      const double z = s.x[i].z();
      Vec3* wall_xi = hist ? &s.wall_hist[i] : nullptr;
      Vec3* top_xi = hist ? &s.top_hist[i] : nullptr;
      if (z < a) {
        wall_contact(m, s, i, a - z, Vec3(0, 0, 1), wall_xi, dt, commit, s.f[i], ti, max_overlap);
        turned = true;
        if (commit && hist) s.wall_touch[i] |= 1;
      } else if (commit && hist && (s.wall_touch[i] & 1)) {
        wall_xi->setZero();
        s.wall_touch[i] &= ~1;
      }
      if (top > 0 && z > top - a) {
        wall_contact(m, s, i, z - (top - a), Vec3(0, 0, -1), top_xi, dt, commit, s.f[i], ti,
                     max_overlap);
        turned = true;
        if (commit && hist) s.wall_touch[i] |= 2;
      } else if (commit && hist && (s.wall_touch[i] & 2)) {
        top_xi->setZero();
        s.wall_touch[i] &= ~2;
      }
      if (m.on.rotation && turned) {
        s.torque[i] += ti;
        s.torque_set[i] = 1;
      }
    }
    // the far dipole part, held between its updates (terms/dipole.h)
    if (m.on.dipole)
      for (int i = begin; i < end; ++i) s.f[i] += s.f_far[i];
  }
};

using BodyFn = void (*)(const Model&, State&, double, bool, int, int, double&);

// particles per block of the first pass: their state (~0.3 kB each) stays in a core's L2
// cache from the integrator's kick to the slots' gather
constexpr int kPassBlock = 1024;
// rows per part of the one-thread sweep, and the first pass's lead over them beyond the
// entries' reach: the fewer, the less of the state lies between a particle's first pass
// and its row (~0.3 kB each)
constexpr int kSweepBlock = 256;
// the sweep pays while the state between a particle's first pass and its row stays in a
// core's L2 cache: measured on a 1 MB L2, a moving bed at 8000 particles (entries reach
// 450-640 slots) took 0.90x the time of the two passes, at 32000 (909 slots) 1.03x, a
// suspension of 1e5 (1621 slots) 1.16x
constexpr int kSweepMaxReach = 768;

BodyFn body_fn(const Model& m) {
  using D = terms::Dispatch<terms::BodyTerms, 0, BodyRange<std::tuple<>>>;
  return D::pick(terms::active_mask<terms::BodyTerms>(m), 0);
}

}  // namespace

void compute_far_forces(const Model& m, State& s, ThreadPool*) {
  // each pair once with its reaction (half the work of a row-parallel full list), serial:
  // one pass every dipole_far_every steps, and any thread count gives the same bits
  terms::MagneticDipole::far_pass(m, s);
}

void compute_forces(const Model& m, State& s, double dt, bool commit, ThreadPool* pool,
                    const StepEnds* ends) {
  const int n = m.n;
  auto* const open = ends ? ends->open : nullptr;
  auto* const close = ends ? ends->close : nullptr;
  // the far dipole part at its interval, held between; none when every pair within the
  // cut-off is in the near list (split at the cut-off)
  const bool far_due =
      m.on.dipole && m.dipole_split < m.dipole_cutoff &&
      (m.dipole_far_every <= 1 || (s.step % m.dipole_far_every == 0 && s.far_step != s.step));
  // the particles move within the first pass when nothing in it reads another particle's
  // position: the far part reads them all, and a slot gathers another storage index's
  // unless the state is stored in the slots' order
  const bool open_in_pass = open && !far_due && s.slots_are_storage;
  // closing a particle as its row ends walks the state in slot order: in the storage
  // order's, or after the rows in a pass of its own (by id, that order is scattered)
  auto* const close_in_rows = s.slots_are_storage ? close : nullptr;
  auto close_after = [&] {
    if (close && !close_in_rows) for_particles(pool, n, [&](int b, int e) { close(m, s, b, e); });
  };
  if (open && !open_in_pass) for_particles(pool, n, [&](int b, int e) { open(m, s, b, e); });
  if (far_due) {
    compute_far_forces(m, s, pool);
    s.far_step = s.step;
  }
  const BodyFn body_terms = body_fn(m);
  // the skin criterion of the next step's list check (neighbor.h), taken here when the
  // pass moves the particles (their last move before that check): the largest drift
  // dt |v| of the pass adds to the bound s.skin_travel, and only a bound beyond skin/2
  // needs the exact pass over x and x_at_build. the same answer as that pass at every
  // check; the margin covers the rounding of the sums
  const bool track = open_in_pass && s.x_at_build.size() == s.x.size();
  const bool skin_in_pass = track && (s.step + 1) % m.every_neighbor == 0;
  if (!open_in_pass) s.skin_travel = std::numeric_limits<double>::infinity();
  std::atomic<uint64_t> drift2{0};  // largest |v|^2 of the pass, as its (ordered) bits
  // one pass over the particles (body terms, walls, the held far part, the slots) in
  // blocks that stay in the cache, then one over the pair rows, which completes each
  // particle's force as its row ends (close finishes it there)
  auto first = [&](int begin, int end, double& ov) {
    for (int b = begin; b < end; b += kPassBlock) {
      const int e = std::min(end, b + kPassBlock);
      if (open_in_pass) open(m, s, b, e);
      if (track) {
        double v2 = 0;
        for (int i = b; i < e; ++i) v2 = std::max(v2, s.v[i].squaredNorm());
        uint64_t bits, seen = drift2.load(std::memory_order_relaxed);
        std::memcpy(&bits, &v2, sizeof bits);  // non-negative doubles order as their bits
        while (bits > seen &&
               !drift2.compare_exchange_weak(seen, bits, std::memory_order_relaxed)) {
        }
      }
      body_terms(m, s, dt, commit, b, e, ov);
      gather_slots(m, s, b, e);
    }
  };
  auto record_skin = [&] {
    if (!track) return;
    double v2;
    const uint64_t bits = drift2.load(std::memory_order_relaxed);
    std::memcpy(&v2, &bits, sizeof v2);
    s.skin_travel += m.dt * std::sqrt(v2);
    if (!skin_in_pass) return;
    s.moved_step = s.step + 1;
    s.moved = s.skin_travel > 0.5 * m.skin * (1 - 1e-6) && beyond_half_skin(m, s, pool);
  };
  // a sweep: the rows [begin, end) of a block follow the first pass of the slots [done,
  // stop) a little ahead of them (as far as their entries reach: state.h PairList
  // sweep_reach), so the rows and the closing kick find their particles still in the cache.
  // before each run of rows, edge(reach) readies what lies beyond stop up to slot reach;
  // after it, ran(e) sees the rows done up to e (a run also ends at cut). the same bits as
  // the first pass over all and then the rows (each is per particle, in any order and
  // partition)
  auto sweep = [&](int begin, int end, int done, int stop, int cut, double& ov_b, auto&& edge,
                   auto&& ran) {
    for (int r = begin; r < end;) {
      int e = std::min(end, r + kSweepBlock);
      if (r < cut && e > cut) e = cut;
      const int64_t reach = int64_t{e} + s.near.sweep_reach;
      const int need = static_cast<int>(std::min<int64_t>(stop, reach));
      if (done < need) {
        const int upto = static_cast<int>(std::min<int64_t>(stop, int64_t{need} + kSweepBlock));
        first(done, upto, ov_b);
        done = upto;
      }
      edge(reach);
      pair_rows_part(m, s, dt, commit, begin, end, r, e, ov_b, close_in_rows);
      ran(e);
      r = e;
    }
    if (done < stop) first(done, stop, ov_b);
  };
  // the threaded loop needs the per-entry results (sized for numerics.threads > 1)
  if (!pool || pool->chunks_for(n) <= 1 || s.pair.ef.size() != s.near.j.size()) {
    double ov = 0;
    if (!s.slots_are_storage || s.near.sweep_reach > kSweepMaxReach) {
      first(0, n, ov);
      pair_rows(m, s, dt, commit, 0, n, ov, close_in_rows);
    } else {
      // one sweep over all rows, the slots that entries reach across a periodic side (from
      // sweep_tail on) passed first
      const int tail = std::clamp(s.near.sweep_tail, 0, n);
      first(tail, n, ov);
      sweep(
          0, n, 0, tail, 0, ov, [](int64_t) {}, [](int) {});
    }
    record_skin();
    close_after();
    s.max_overlap_rel = ov;
    return;
  }
  // threads: the pair rows in one block per thread (pool->row_split(): equal shares of the
  // list's entries at first, then of the time each block took, its sums included: a
  // thread's wake-up is left out, so a block whose thread was once late is not shrunk for
  // good). the slots of a block that an earlier block's rows reach are summed
  // from their kept entries (reduce_pairs, in the order one block adds them) once every
  // row reaching them is done: its head (the slots within the list's reach of the block's
  // start) by the block before, right after that block's own rows, when the head's rows
  // are done by then (else by the block itself); the rest (reached only across the
  // periodic side, from the wrap rows at the start of the order) by the block itself after
  // its rows. nothing a later row reads or writes; the sums are the same for any split.
  // the largest overlap is reduced per block (max is exact: order does not matter)
  PartSlot* slot = pool->chunk_slots();
  BalancedSplit& split = pool->row_split();
  split.prepare(n, std::min(pool->threads(), std::max(1, n / kMinItemsPerThread)),
                s.near.offset.data());
  const int parts = split.parts();
  const PairList& L = s.near;
  const int tail = std::clamp(L.sweep_tail, 0, n);
  auto head_end = [&](int b) {
    return static_cast<int>(
        std::min<int64_t>(split.end(b), int64_t{split.begin(b)} + L.sweep_reach + 1));
  };
  // one job, each block sweeping its rows behind its own first pass (as one thread does),
  // when the blocks hold the list's edges: each block longer than the reach (a block's rows
  // reach the next block's head only), the wrap rows in the first block and the slots they
  // reach in the last, beyond its head. else the first pass in chunks, then the rows
  bool one_job = open_in_pass && parts >= 2 && L.sweep_reach <= kSweepMaxReach &&
                 L.wrap_rows_end <= split.end(0) && tail >= head_end(parts - 1);
  for (int b = 1; b < parts && one_job; ++b) one_job = head_end(b) < split.end(b);
  double ov = 0;
  if (!one_job) {
    auto chunk_first = [&](int chunk, int begin, int end) {
      slot[chunk].value = 0;
      first(begin, end, slot[chunk].value);
    };
    pool->for_chunks(n, chunk_first);
    for (int c = 0; c < pool->chunks_for(n); ++c) ov = std::max(ov, slot[c].value);
    record_skin();  // after the slots are read: its exact pass may use them
  }
  for (int b = 0; b < parts; ++b) slot[b].value = 0;
  // progress[b]: 1 once the block's first rows are done (block 0: the wrap rows; later
  // blocks: their head's rows), 2 once all its rows are; head_taken[b]: the head's sums
  // taken. one job: passed[b] (b >= 1) once the head of block b had its first pass (by the
  // block or, when it is late, by the block before: pass_taken), passed[0] once the slots
  // the wrap rows reach had theirs (by block 0)
  std::atomic<uint32_t> progress[BalancedSplit::kMaxParts], passed[BalancedSplit::kMaxParts];
  std::atomic<bool> head_taken[BalancedSplit::kMaxParts], pass_taken[BalancedSplit::kMaxParts];
  for (int b = 0; b < parts; ++b) {
    progress[b].store(0, std::memory_order_relaxed);
    passed[b].store(0, std::memory_order_relaxed);
    head_taken[b].store(false, std::memory_order_relaxed);
    pass_taken[b].store(false, std::memory_order_relaxed);
  }
  auto mark = [](std::atomic<uint32_t>& a, uint32_t v) {
    a.store(v, std::memory_order_release);
    a.notify_all();
  };
  auto sum_head = [&](int b) {
    if (!head_taken[b].exchange(true, std::memory_order_acq_rel))
      reduce_pairs(m, s, split.begin(b), split.begin(b), head_end(b), close_in_rows);
  };
  // the first pass of block b's head by whichever thread claims it first; the other waits
  // for the thread that holds it, never for a block nobody has taken yet
  auto pass_head = [&](int b, double& ov_b) {
    if (!pass_taken[b].exchange(true, std::memory_order_acq_rel)) {
      first(split.begin(b), head_end(b), ov_b);
      mark(passed[b], 1);
    } else {
      wait_at_least(passed[b], 1);
    }
  };
  // the block's rows (in one job: behind its first pass), with the progress marks
  auto block_rows = [&](int block, double& ov_b) {
    const int begin = split.begin(block), end = split.end(block);
    const int first_rows = block == 0 ? std::clamp(L.wrap_rows_end, begin, end) : head_end(block);
    if (!one_job) {
      pair_rows_part(m, s, dt, commit, begin, end, begin, first_rows, ov_b, close_in_rows);
      mark(progress[block], 1);
      pair_rows_part(m, s, dt, commit, begin, end, first_rows, end, ov_b, close_in_rows);
      return;
    }
    if (first_rows == begin) mark(progress[block], 1);
    const bool last = block == parts - 1;
    const int stop = last ? tail : end;  // this block's own first pass ends here
    int done = begin;                    // [begin, done) and the edges passed
    if (block == 0) {
      first(tail, n, ov_b);  // the slots the wrap rows reach (in the last block)
      mark(passed[0], 1);
    } else {
      pass_head(block, ov_b);
      done = head_end(block);
    }
    bool next_head = block + 1 >= parts, wrap_slots = !last;
    auto edge = [&](int64_t reach) {
      if (!next_head && reach > end) {  // the rows reach the next block's head
        pass_head(block + 1, ov_b);
        next_head = true;
      }
      if (!wrap_slots && reach > tail) {  // the rows reach the slots block 0 passed
        wait_at_least(passed[0], 1);
        wrap_slots = true;
      }
    };
    sweep(begin, end, done, stop, first_rows, ov_b, edge, [&](int e) {
      if (e == first_rows) mark(progress[block], 1);
    });
  };
  auto rows = [&](int block, int, int) {
    const auto t0 = std::chrono::steady_clock::now();
    const int begin = split.begin(block), end = split.end(block);
    block_rows(block, slot[block].value);
    mark(progress[block], 2);
    // a thread waits on earlier blocks only: never on a block nobody has taken yet
    auto earlier_done = [&] {
      for (int b = 0; b < block; ++b) wait_at_least(progress[b], 2);
    };
    // the next block's head, if its rows are done already
    if (block + 1 < parts && progress[block + 1].load(std::memory_order_acquire) >= 1) {
      earlier_done();
      sum_head(block + 1);
    }
    if (block > 0) {
      // the rest: from earlier blocks, only the wrap rows reach it
      for (int b = 0; b < block && split.begin(b) < L.wrap_rows_end; ++b)
        wait_at_least(progress[b], b == 0 && L.wrap_rows_end <= split.end(0) ? 1 : 2);
      reduce_pairs(m, s, begin, head_end(block), end, close_in_rows);
      // the head, if the block before did not take it
      if (!head_taken[block].load(std::memory_order_acquire)) {
        earlier_done();
        sum_head(block);
      }
    }
    split.record(block,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  pool->for_chunks(parts, rows, 1);
  split.rebalance();
  for (int b = 0; b < parts; ++b) ov = std::max(ov, slot[b].value);
  if (one_job) {
    record_skin();  // after the slots are read: its exact pass may use them
    ++s.swept_block_steps;
  }
  close_after();
  s.max_overlap_rel = ov;
}

}  // namespace magfilt
