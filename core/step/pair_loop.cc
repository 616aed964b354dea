// pair_loop.cc: the near pair loop (pair_loop.h). every list entry is one pair image
// (half list): the terms give the force F on the row particle i, the partner j receives
// -F and the torques -a_i (n x F_t), -a_j (n x F_t).
// thread-count independence: the slot sum of particle q is, in this order, -F_k of every
// entry k whose partner is q, in increasing k (rows before q, then q's own periodic
// self-images), then q's own row sum. the rows run in blocks (one per thread, in the
// list's spatial order); a block adds at once the entries whose partner it holds and that
// no earlier row reaches, and keeps the others (the first slots of a block, within reach
// of the block before) per entry; reduce_pairs adds those in the same order. one block
// or many: the same additions in the same order, the same bits.
#include "core/step/pair_loop.h"

#include <cstdint>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/terms/lists.h"

namespace magfilt {

void gather_slots(const Model& m, State& s, int begin, int end) {
  if (s.slots_are_storage) return;  // read in place (slot_view)
  PairScratch& w = s.pair;
  const bool rot = m.on.rotation, dip = m.on.dipole;
  // sized at list builds and restores when the state is not in the slots' order; a state
  // put back into id order since (the run's outputs) is sized here once
  if (static_cast<int>(w.v.size()) != m.n) {
    w.v.resize(m.n);
    if (rot) w.w.resize(m.n);
    if (dip) w.mom.resize(m.n);
  }
  for (int p = begin; p < end; ++p) {
    const int id = s.slot_id[p];
    w.x[p] = s.x[id];
    w.v[p] = s.v[id];
    if (rot) w.w[p] = s.omega[id];
    if (dip) w.mom[p] = s.m[id];
  }
}

SlotView slot_view(const State& s) {
  const PairScratch& w = s.pair;
  SlotView v;
  v.a = w.a.data();
  v.mass = w.mass.data();
  if (s.slots_are_storage) {
    v.x = s.x.data(), v.v = s.v.data(), v.w = s.omega.data(), v.mom = s.m.data();
  } else {
    v.x = w.x.data(), v.v = w.v.data(), v.w = w.w.data(), v.mom = w.mom.data();
  }
  return v;
}

namespace {

// a slot's completed pair sum onto its particle. a sum of +0 in every component (no pair
// added to it) is left out, whichever path completed it, so a slot no contact touched need
// not be read (Rows::finish_row), and the bits are the same for any partition
[[gnu::always_inline]] inline bool add_sum(Vec3& to, const Vec3& sum) {
  uint64_t b[3];
  std::memcpy(b, sum.data(), sizeof b);
  if ((b[0] | b[1] | b[2]) == 0) return false;
  to += sum;
  return true;
}

// a torque sum onto its particle, marking the torque set (State::torque_set)
[[gnu::always_inline]] inline void add_torque(State& s, int i, const Vec3& sum) {
  if (add_sum(s.torque[i], sum)) s.torque_set[i] = 1;
}

template <class Terms, int kRot>
struct Rows;

template <class... T, int kRot>
struct Rows<std::tuple<T...>, kRot> {
  // a term beyond contact needs the geometry of every entry
  static constexpr bool kBeyondContact = (... || !terms::contact_term<T>());
  // the contact terms lead the list: an entry's sum adds them first, as the lanes do
  static_assert(terms::contacts_first<std::tuple<T...>>());
  static constexpr bool kFriction = (... || std::is_same_v<T, terms::ContactTangential>);
  static constexpr bool kTorque = kRot != 0 && kFriction;

  // rows [from, to) of the block [begin, end)
  static void run(const Model& m, State& s, double dt, bool commit, int begin, int end, int from,
                  int to, double& max_overlap, RangeFn close) {
    if constexpr (!kBeyondContact)
      contacts_only(m, s, dt, commit, begin, end, from, to, max_overlap, close);
    else
      every_entry(m, s, dt, commit, begin, end, from, to, max_overlap, close);
  }

  // p's sum complete (every entry reaching it added): onto the particle. the row's own sum
  // fi, ti (every_entry), or held in own_f, own_t (contacts_only: fi, ti zero). false when
  // an earlier block reaches p: reduce_pairs completes it
  // kSparse (contacts_only): a slot no contact touched has zero sums, which add nothing
  // (add_sum): its finish reads none of them
  template <bool kSparse = false>
  [[gnu::always_inline]] static bool finish_row(State& s, int begin, int p, const Vec3& fi,
                                                const Vec3& ti) {
    PairScratch& w = s.pair;
    if (s.near.first_row[p] < begin) {
      if constexpr (!kSparse) {
        w.own_f[p] += fi;
        if constexpr (kTorque) w.own_t[p] += ti;
      }
      return false;
    }
    if constexpr (kSparse) {
      if (!w.touched[p]) return true;
      w.touched[p] = 0;
    }
    const int i = s.slot_id[p];
    add_sum(s.f[i], w.f[p] + (w.own_f[p] + fi));
    w.f[p].setZero();
    w.own_f[p].setZero();
    if constexpr (kTorque) {
      add_torque(s, i, w.t[p] + (w.own_t[p] + ti));
      w.t[p].setZero();
      w.own_t[p].setZero();
    }
    return true;
  }

  static constexpr int kCloseRun = 32;  // rows of every_entry closed together

  // the particles finished in a run of rows closed together (slot == storage index where
  // close is given), those reduce_pairs completes left out
  struct Closing {
    const Model& m;
    State& s;
    RangeFn close;
    int run = 0;  // first finished slot not closed yet
    void finished(int p, bool here) {
      if (here) return;
      flush(p);
      run = p + 1;
    }
    void flush(int p_end) {
      if (close && run < p_end) close(m, s, run, p_end);
      run = p_end;
    }
  };

  // one entry's result into the row's sums and the partner's: at once when the partner's
  // sum completes in this block, else kept per entry for reduce_pairs
  [[gnu::always_inline]] static void add_entry(PairScratch& w, bool in_block, const terms::Pair& e,
                                               const terms::PairOut& o, Vec3& fi, Vec3& ti,
                                               double& max_ov) {
    // overlap / diameter against the largest so far, divided only when it is larger
    if (o.overlap > max_ov * o.overlap_d) max_ov = o.overlap / o.overlap_d;
    fi += o.f;
    if constexpr (kTorque) ti -= e.ai * o.c;
    if (in_block) {
      w.f[e.q] -= o.f;
      if constexpr (kTorque) w.t[e.q] -= e.aj * o.c;
    } else {
      w.ef[e.k] = o.f;
      if constexpr (kTorque) w.ec[e.k] = o.c;
    }
  }

  // whether every entry of rows [p0, p1] has its partner's sum completed by the block
  // [begin, end) (state.h PairList: only the wrap rows reach beyond sweep_reach, into the
  // slots from sweep_tail on; a slot's first row lies within the reach before it)
  static bool inner_rows(const PairList& L, int begin, int end, int p0, int p1) {
    const int64_t reach = L.sweep_reach;
    return p0 >= std::max<int64_t>(L.wrap_rows_end, begin + reach) &&
           p1 + reach < std::min(end, L.sweep_tail);
  }

  // only contact terms act: an open entry adds nothing (a sum less +0 is itself), so the
  // rows walk the batch's contacts, not the entries. a run of entries at a time: its
  // contacts add to their rows' sums (own_f, own_t), then the rows it completes are
  // finished: no branch depends on where a row ends, which a moving bed cannot predict
  // (the scan's touching test is the one left)
  static void contacts_only(const Model& m, State& s, double dt, bool commit, int begin, int end,
                            int from, int to, double& max_overlap, RangeFn close) {
    PairList& L = s.near;
    PairScratch& w = s.pair;
    const int* first = L.first_row.data();
    terms::ContactBatch contacts;
    const int k_last = L.offset[to];
    const SlotView sv = slot_view(s);
    const terms::PairCtx c{m, sv, L.hist.data(), dt, commit, &contacts};
    // one block of every row completes every sum; else the entries whose partner's sum
    // another block completes are kept per entry (reduce_pairs), zero when open
    const bool whole = begin == 0 && end == static_cast<int>(L.offset.size()) - 1;
    const Vec3 zero = Vec3::Zero();
    double max_ov = max_overlap;
    int p_done = from;  // rows before p_done are finished
    Closing closing{m, s, close, from};
    for (int k0 = L.offset[from]; k0 < k_last;) {
      contacts.fill<kTorque, kFriction>(m, sv, L, k0, k_last, dt, commit);
      const int k1 = contacts.k_end;
      if (!whole && !inner_rows(L, begin, end, L.row[k0], L.row[k1 - 1]))
        for (int k = k0; k < k1; ++k) {
          const int q = L.j[k];
          if (!(q < end && first[q] >= begin)) {
            w.ef[k].setZero();
            if constexpr (kTorque) w.ec[k].setZero();
          }
        }
      for (int n = 0; n < contacts.count; ++n) {
        terms::Pair e;
        e.k = contacts.k[n];
        e.p = contacts.p[n];
        e.q = contacts.q[n];
        e.ai = sv.a[e.p];
        terms::PairOut o;
        (T::template add<kTorque>(c, e, o), ...);
        const bool in_block = whole || (e.q < end && first[e.q] >= begin);
        add_entry(w, in_block, e, o, w.own_f[e.p], w.own_t[e.p], max_ov);
        w.touched[e.p] = 1;
        if (in_block) w.touched[e.q] = 1;
      }
      k0 = k1;
      for (; p_done < to && L.offset[p_done + 1] <= k0; ++p_done)
        closing.finished(p_done, finish_row<true>(s, begin, p_done, zero, zero));
      closing.flush(p_done);
    }
    for (; p_done < to; ++p_done)
      closing.finished(p_done, finish_row<true>(s, begin, p_done, zero, zero));
    closing.flush(to);
    max_overlap = max_ov;
  }

  // a term beyond contact acts: every entry is visited, a run of entries at a time in
  // lanes (terms/pair_lanes.h): the contact terms put each contact's result into its lane,
  // the terms beyond contact add theirs over all lanes, then the lanes go to their rows'
  // and partners' sums in entry order (the same additions, in the same order, as each
  // entry's terms one after the other)
  static void every_entry(const Model& m, State& s, double dt, bool commit, int begin, int end,
                          int from, int to, double& max_overlap, RangeFn close) {
    PairList& L = s.near;
    PairScratch& w = s.pair;
    const int* first = L.first_row.data();
    const int* offset = L.offset.data();
    terms::ContactBatch contacts;
    terms::PairLanes lanes;
    Vec3 lane_c[terms::PairLanes::kCap];  // n x F_t of a contact's lane, else zero (kTorque)
    const int k_last = offset[to];
    const SlotView sv = slot_view(s);
    const terms::PairCtx c{m, sv, L.hist.data(), dt, commit, &contacts};
    double max_ov = max_overlap;
    Closing closing{m, s, close, from};
    int p = from;  // the row of the next entry, and its sums so far
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    auto finish = [&] {
      closing.finished(p, finish_row(s, begin, p, fi, ti));
      if (p + 1 - closing.run >= kCloseRun) closing.flush(p + 1);  // while in the cache
      ++p;
      fi.setZero();
      ti.setZero();
    };
    for (int k0 = offset[from]; k0 < k_last;) {
      // a run: up to kCap entries, or the entries of the batch's kCap contacts
      lanes.load(m, sv, L, k0, std::min(k_last, k0 + terms::PairLanes::kCap));
      contacts.fill<kTorque, kFriction>(m, sv, L, lanes, dt, commit);
      const int k1 = contacts.k_end;
      if constexpr (kTorque)
        for (int l = 0; l < lanes.n; ++l) lane_c[l].setZero();
      for (int n = 0; n < contacts.count; ++n) {
        terms::Pair e;
        e.k = contacts.k[n];
        e.p = contacts.p[n];
        e.q = contacts.q[n];
        e.ai = sv.a[e.p];
        terms::PairOut o;
        (add_contact<T>(c, e, o), ...);
        if (o.overlap > max_ov * o.overlap_d) max_ov = o.overlap / o.overlap_d;
        const int l = e.k - k0;
        lanes.fx[l] = o.f.x(), lanes.fy[l] = o.f.y(), lanes.fz[l] = o.f.z();
        if constexpr (kTorque) lane_c[l] = o.c;
      }
      (add_beyond_contact<T>(c, lanes), ...);
      for (int l = 0; l < lanes.n; ++l) {
        const int k = k0 + l;
        while (k == offset[p + 1]) finish();
        const Vec3 f(lanes.fx[l], lanes.fy[l], lanes.fz[l]);
        const int q = lanes.q[l];
        fi += f;
        if constexpr (kTorque) ti -= lanes.ai[l] * lane_c[l];
        if (q < end && first[q] >= begin) {
          w.f[q] -= f;
          if constexpr (kTorque) w.t[q] -= lanes.aj[l] * lane_c[l];
        } else {
          w.ef[k] = f;
          if constexpr (kTorque) w.ec[k] = lane_c[l];
        }
      }
      k0 = k1;
    }
    while (p < to) finish();
    closing.flush(to);
    max_overlap = max_ov;
  }

  template <class U>
  [[gnu::always_inline]] static void add_contact(const terms::PairCtx& c, terms::Pair& e,
                                                 terms::PairOut& o) {
    if constexpr (terms::contact_term<U>()) U::template add<kTorque>(c, e, o);
  }
  template <class U>
  [[gnu::always_inline]] static void add_beyond_contact(const terms::PairCtx& c,
                                                        terms::PairLanes& l) {
    if constexpr (!terms::contact_term<U>()) terms::add_over_lanes<U, kTorque>(c, l);
  }
};

using RowsFn = void (*)(const Model&, State&, double, bool, int, int, int, int, double&, RangeFn);

struct RowsTable {
  template <class Subset, int kExtra>
  static constexpr RowsFn get() {
    return &Rows<Subset, kExtra>::run;
  }
};

}  // namespace

void pair_rows(const Model& m, State& s, double dt, bool commit, int begin, int end,
               double& max_overlap, RangeFn close) {
  pair_rows_part(m, s, dt, commit, begin, end, begin, end, max_overlap, close);
}

void pair_rows_part(const Model& m, State& s, double dt, bool commit, int begin, int end, int from,
                    int to, double& max_overlap, RangeFn close) {
  const unsigned mask = terms::active_mask<terms::PairTerms>(m);
  const unsigned rot = m.on.rotation ? 1 : 0;
  terms::Dispatch<terms::PairTerms, 1, RowsTable>::pick(mask, rot)(m, s, dt, commit, begin, end,
                                                                   from, to, max_overlap, close);
}

void reduce_pairs(const Model& m, State& s, int begin, int from, int to, RangeFn close) {
  const PairList& L = s.near;
  PairScratch& w = s.pair;
  const bool torque = m.on.rotation && m.on.tangential;
  for (int q = from; q < to; ++q) {
    if (L.first_row[q] >= begin) continue;  // completed by its block's rows
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    const double a = w.a[q];
    for (int r = L.rev_offset[q]; r < L.rev_offset[q + 1]; ++r) {
      const int k = L.rev_k[r];
      f -= w.ef[k];
      if (torque) t -= a * w.ec[k];
    }
    const int i = s.slot_id[q];
    add_sum(s.f[i], f + w.own_f[q]);
    w.own_f[q].setZero();
    if (torque) {
      add_torque(s, i, t + w.own_t[q]);
      w.own_t[q].setZero();
    }
    w.touched[q] = 0;
    if (close) close(m, s, i, i + 1);
  }
}

}  // namespace magfilt
