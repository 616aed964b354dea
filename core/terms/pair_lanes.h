// pair_lanes.h: a run of near-list entries laid out for the terms that act across a gap
// (double layer, van der Waals, magnetic dipole). every entry is one lane: its geometry
// (r_ij, |r_ij|^2, |r_ij|, the radii) and the force on the row particle so far. the pair
// loop (core/step/pair_loop.cc every_entry) fills the lanes, puts each contact's result
// into its lane, and lets every such term add its force over all lanes in one loop: no
// branch per entry, so the compiler vectorizes a term's square roots and divisions,
// where entry by entry the loop waits on each one's latency. the lanes hold the same
// additions in the same order as the terms' add() per entry: the same bits.
#pragma once

#include <cmath>

#include "core/terms/pair_term.h"

// gcc: the loop in 8-, 4- and 2-wide vectors, picked at load time (clang has no clones of
// templates; the contact batch's loop is a template)
#if defined(__clang__)
#define MAGFILT_VECTOR_CLONES
#else
#define MAGFILT_VECTOR_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
#endif

namespace magfilt::terms {

// list entry k: its row and partner slots, r_ij = x_i - (x_j + shift) and |r_ij|^2, as
// every pass over the near list takes them (the same bits in each)
struct EntryGeometry {
  int p, q;
  double dx, dy, dz, r2;
};
[[gnu::always_inline]] inline EntryGeometry entry_geometry(const Model& m, const SlotView& sv,
                                                           const PairList& L, int k) {
  EntryGeometry g;
  g.p = L.row[k], g.q = L.j[k];
  const Vec3& xi = sv.x[g.p];
  const Vec3& xj = sv.x[g.q];
  g.dx = xi.x() - xj.x() - L.sx[k] * m.lx;
  g.dy = xi.y() - xj.y() - L.sy[k] * m.ly;
  g.dz = xi.z() - xj.z();
  g.r2 = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
  return g;
}

struct PairLanes {
  static constexpr int kCap = 64;    // entries of a run (~7 KB: the run stays in L1)
  int n = 0;                         // lanes in use
  int k0 = 0;                        // list entry of lane 0 (lane l is entry k0 + l)
  alignas(64) int p[kCap], q[kCap];  // row and partner slots
  alignas(64) double dx[kCap], dy[kCap], dz[kCap], r2[kCap], r[kCap];
  alignas(64) double ai[kCap], aj[kCap];
  alignas(64) double fx[kCap], fy[kCap], fz[kCap];  // force on the row particle [N]

  // the entries [k_begin, k_end) of list L (at most kCap), the slots sv; forces zero.
  // r_ij = x_i - (x_j + shift) and its norm as the per-entry loop takes them
  void load(const Model& m, const SlotView& sv, const PairList& L, int k_begin, int k_end) {
    k0 = k_begin;
    n = k_end - k_begin;
    for (int l = 0; l < n; ++l) {
      const EntryGeometry g = entry_geometry(m, sv, L, k_begin + l);
      p[l] = g.p, q[l] = g.q;
      dx[l] = g.dx, dy[l] = g.dy, dz[l] = g.dz, r2[l] = g.r2;
      ai[l] = sv.a[g.p], aj[l] = sv.a[g.q];
      fx[l] = 0, fy[l] = 0, fz[l] = 0;
    }
    roots(r2, r, n);
  }

  // r[l] = sqrt(r2[l]): in the widest vectors the processor has (the same bits in any)
  MAGFILT_VECTOR_CLONES static void roots(const double* r2, double* r, int n) {
    for (int l = 0; l < n; ++l) r[l] = std::sqrt(r2[l]);
  }

  // lane l as one entry, for a term's add()
  Pair pair(int l) const {
    Pair e;
    e.p = p[l], e.q = q[l], e.k = k0 + l;
    e.ai = ai[l], e.aj = aj[l];
    e.d = Vec3(dx[l], dy[l], dz[l]);
    e.r2 = r2[l], e.r = r[l];
    return e;
  }
};

// term T's add() lane by lane
template <class T, bool kRot>
[[gnu::always_inline]] inline void add_each_lane(const PairCtx& c, PairLanes& l) {
  for (int i = 0; i < l.n; ++i) {
    Pair e = l.pair(i);
    PairOut o;
    o.f = Vec3(l.fx[i], l.fy[i], l.fz[i]);
    T::template add<kRot>(c, e, o);
    l.fx[i] = o.f.x(), l.fy[i] = o.f.y(), l.fz[i] = o.f.z();
  }
}

// term T's force over every lane: T::add_lanes when the term has it (a loop over the
// lanes that vectorizes), else its add() lane by lane
template <class T, bool kRot>
[[gnu::always_inline]] inline void add_over_lanes(const PairCtx& c, PairLanes& l) {
  if constexpr (requires { T::template add_lanes<kRot>(c, l); })
    T::template add_lanes<kRot>(c, l);
  else
    add_each_lane<T, kRot>(c, l);
}

}  // namespace magfilt::terms
