// pair_loop.cc: the near pair loop (pair_loop.h). every list entry is one pair image
// (half list): the terms give the force F on the row particle i, the partner j receives
// -F and the torques -a_i (n x F_t), -a_j (n x F_t).
// thread-count independence: a serial scatter adds to the slot sum of particle q first
// -F_k of every entry k whose partner is q, in increasing k (rows before q, then q's own
// periodic self-images), then q's own row sum. the threaded loop stores F_k and the row
// sums and adds them in exactly that order (reduce_pairs), so both give the same bits.
#include "core/step/pair_loop.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/terms/lists.h"

namespace magfilt {

void gather_slots(const Model& m, State& s, int begin, int end) {
  PairScratch& w = s.pair;
  const bool rot = m.on.rotation, dip = m.on.dipole;
  for (int p = begin; p < end; ++p) {
    const int id = s.slot_id[p];
    PairSlot& h = w.hot[p];
    h.x = s.x[id];
    h.v = s.v[id];
    if (rot) h.w = s.omega[id];
    if (dip) w.mom[p] = s.m[id];
  }
}

namespace {

template <class Terms, int kRot>
struct Rows;

template <class... T, int kRot>
struct Rows<std::tuple<T...>, kRot> {
  // a term beyond contact needs the centre distance of every entry
  static constexpr bool kBeyondContact =
      (... || (std::is_same_v<T, terms::DoubleLayer> || std::is_same_v<T, terms::VanDerWaals> ||
               std::is_same_v<T, terms::MagneticDipole>));
  static constexpr bool kFriction = (... || std::is_same_v<T, terms::ContactTangential>);
  static constexpr bool kTorque = kRot != 0 && kFriction;

  static void run(const Model& m, State& s, double dt, bool commit, bool scatter, int begin,
                  int end, double& max_overlap) {
    PairList& L = s.near;
    PairScratch& w = s.pair;
    // the contacts of the entries ahead, evaluated together (terms/contact_batch.h)
    terms::ContactBatch contacts;
    const int k_last = L.offset[end];
    contacts.k_end = L.offset[begin];
    const terms::PairCtx c{m, w.hot.data(), w.mom.data(), L.hist.data(), dt, commit, &contacts};
    double max_ov = max_overlap;
    for (int p = begin; p < end; ++p) {
      const PairSlot& si = w.hot[p];
      Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
      for (int k = L.offset[p]; k < L.offset[p + 1]; ++k) {
        if (k == contacts.k_end)
          contacts.fill<kTorque, kFriction>(m, w.hot.data(), L, p, k, k_last, dt, commit);
        terms::Pair e;
        e.p = p;
        e.q = L.j[k];
        e.k = k;
        e.ai = si.a;
        // the contact terms read the batch (ContactNormal sets a_j); the terms beyond
        // contact need the geometry
        if constexpr (kBeyondContact) {
          const PairSlot& sj = w.hot[e.q];
          e.aj = sj.a;
          e.d = si.x - sj.x - Vec3(L.sx[k] * m.lx, L.sy[k] * m.ly, 0.0);
          e.r2 = e.d.squaredNorm();
          e.r = std::sqrt(e.r2);
        }
        terms::PairOut o;
        (T::template add<kTorque>(c, e, o), ...);
        // an open entry adds nothing when only contact terms act (a sum less +0 is itself)
        if constexpr (!kBeyondContact)
          if (!e.touching) {
            if (!scatter) {
              w.ef[k].setZero();
              if constexpr (kTorque) w.ec[k].setZero();
            }
            continue;
          }
        // overlap / diameter against the largest so far, divided only when it is larger
        if (o.overlap > max_ov * o.overlap_d) max_ov = o.overlap / o.overlap_d;
        fi += o.f;
        if constexpr (kTorque) ti -= si.a * o.c;
        if (scatter) {
          w.f[e.q] -= o.f;
          if constexpr (kTorque) w.t[e.q] -= e.aj * o.c;
        } else {
          w.ef[k] = o.f;
          if constexpr (kTorque) w.ec[k] = o.c;
        }
      }
      if (scatter) {
        w.f[p] += fi;
        if constexpr (kTorque) w.t[p] += ti;
      } else {
        w.own_f[p] = fi;
        if constexpr (kTorque) w.own_t[p] = ti;
      }
    }
    max_overlap = max_ov;
  }
};

using RowsFn = void (*)(const Model&, State&, double, bool, bool, int, int, double&);

struct RowsTable {
  template <class Subset, int kExtra>
  static constexpr RowsFn get() {
    return &Rows<Subset, kExtra>::run;
  }
};

}  // namespace

void pair_rows(const Model& m, State& s, double dt, bool commit, bool scatter, int begin, int end,
               double& max_overlap) {
  const unsigned mask = terms::active_mask<terms::PairTerms>(m);
  const unsigned rot = m.on.rotation ? 1 : 0;
  terms::Dispatch<terms::PairTerms, 1, RowsTable>::pick(mask, rot)(m, s, dt, commit, scatter, begin,
                                                                   end, max_overlap);
}

void reduce_pairs(const Model& m, State& s, int begin, int end) {
  const PairList& L = s.near;
  const PairScratch& w = s.pair;
  const bool torque = m.on.rotation && m.on.tangential;
  // by storage index: each thread writes a contiguous range of s.f and s.torque (in slot
  // order the indices are scattered unless the storage is spatial, and two threads would
  // share their cache lines)
  for (int id = begin; id < end; ++id) {
    const int q = s.slot_of[id];
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    const double a = w.hot[q].a;
    for (int r = L.rev_offset[q]; r < L.rev_offset[q + 1]; ++r) {
      const int k = L.rev_k[r];
      f -= w.ef[k];
      if (torque) t -= a * w.ec[k];
    }
    f += w.own_f[q];
    s.f[id] += f;
    if (torque) {
      t += w.own_t[q];
      s.torque[id] += t;
    }
  }
}

void add_slot_sums(const Model& m, State& s, int begin, int end) {
  PairScratch& w = s.pair;
  const bool torque = m.on.rotation && m.on.tangential;
  for (int q = begin; q < end; ++q) {
    const int id = s.slot_id[q];
    s.f[id] += w.f[q];
    w.f[q].setZero();
    if (torque) {
      s.torque[id] += w.t[q];
      w.t[q].setZero();
    }
  }
}

}  // namespace magfilt
