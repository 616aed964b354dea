// contact_batch.h: the contacts of a run of near-list entries, evaluated together. a
// contact's arithmetic is a chain of square roots and divisions (~20 cycles latency each),
// one after the other: evaluated entry by entry the loop waits on that chain. the batch
// first collects the touching entries of up to kCap contacts (a scan of the rows), then
// evaluates the contact law (laws/contact.h) over them in one loop that the compiler
// vectorizes (structure of arrays, no branch but the loop's), then the few sliding
// contacts one by one. the pair loop's terms ContactNormal and ContactTangential read the
// results in entry order; every sum is made in the pair loop's order, so the batch's size
// and boundaries change no bit of the run.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/laws/contact.h"
#include "core/model/model.h"
#include "core/step/state.h"
#include "core/terms/pair_lanes.h"

namespace magfilt::terms {

struct ContactBatch {
  static constexpr int kCap = 32;  // ~12 KB: the batch and its slots stay in L1
  int count = 0;                   // contacts held
  int cursor = 0;                  // next contact the terms read
  int k_end = 0;                   // entries before k_end are scanned
  // collected per contact
  alignas(64) int k[kCap];  // list entry
  alignas(64) int p[kCap];  // its row's slot
  alignas(64) int q[kCap];  // its partner's slot
  alignas(64) double dx[kCap], dy[kCap], dz[kCap], r2[kCap];
  alignas(64) double ai[kCap], aj[kCap], mi[kCap], mj[kCap];
  alignas(64) double vx[kCap], vy[kCap], vz[kCap];  // v_i - v_j
  alignas(64) double wx[kCap], wy[kCap], wz[kCap];  // a_i w_i + a_j w_j
  alignas(64) double xix[kCap], xiy[kCap], xiz[kCap];
  // results per contact
  alignas(64) double r[kCap], nx[kCap], ny[kCap], nz[kCap], overlap[kCap], fn[kCap];
  alignas(64) double ftx[kCap], fty[kCap], ftz[kCap], sx[kCap], sy[kCap], sz[kCap];
  alignas(64) double fsq[kCap], kt[kCap], eta_t[kCap], vtx[kCap], vty[kCap], vtz[kCap];
  // the results as the terms add them: F_n n, F_t, n x F_t, the spring after the step
  Vec3 f_normal[kCap], f_tangential[kCap], n_cross_ft[kCap], spring[kCap];

  // the next contact, if list entry e is one
  bool at(int e) const { return cursor < count && k[cursor] == e; }

  // scans the entries from k_first on, up to k_last or kCap contacts (k_end: the first
  // entry not scanned), and evaluates their contacts (docs/physics.md §4). an open entry's
  // spring is dropped here (commit). an entry's row is the list's (PairList::row): the
  // scan does not look for where a row ends.
  template <bool kRot, bool kTangential>
  void fill(const Model& m, const SlotView& sv, PairList& L, int k_first, int k_last, double dt,
            bool commit) {
    int c = 0;
    int e = k_first;
    for (; e < k_last && c < kCap; ++e) {
      const EntryGeometry g = entry_geometry(m, sv, L, e);
      const int row = g.p, qe = g.q;
      const double a_i = sv.a[row], a_j = sv.a[qe];
      const double rc = a_i + a_j;
      if (g.r2 >= rc * rc) {
        if constexpr (kTangential) drop_spring(L, e, commit);
        continue;
      }
      take<kRot, kTangential>(c, e, row, qe, g.dx, g.dy, g.dz, g.r2, a_i, a_j, sv, L);
      ++c;
    }
    count = c, cursor = 0, k_end = e;
    evaluate<kRot, kTangential>(m, dt);
  }

  // the same for the entries of a run in lanes (terms/pair_lanes.h), whose geometry the
  // lanes hold: the lanes after the kCap-th contact are left to the next run (l.n shrinks)
  template <bool kRot, bool kTangential>
  void fill(const Model& m, const SlotView& sv, PairList& L, PairLanes& l, double dt, bool commit) {
    int c = 0;
    int i = 0;
    for (; i < l.n && c < kCap; ++i) {
      const int e = l.k0 + i;
      const double rc = l.ai[i] + l.aj[i];
      if (l.r2[i] >= rc * rc) {
        if constexpr (kTangential) drop_spring(L, e, commit);
        continue;
      }
      take<kRot, kTangential>(c, e, l.p[i], l.q[i], l.dx[i], l.dy[i], l.dz[i], l.r2[i], l.ai[i],
                              l.aj[i], sv, L);
      ++c;
    }
    l.n = i;
    count = c, cursor = 0, k_end = l.k0 + i;
    evaluate<kRot, kTangential>(m, dt);
  }

 private:
  // an open entry's spring, dropped (commit); it is mostly zero already: no store then
  [[gnu::always_inline]] static void drop_spring(PairList& L, int e, bool commit) {
    Vec3& h = L.hist[e];
    if (commit && (h.x() != 0 || h.y() != 0 || h.z() != 0)) h.setZero();
  }

  // entry e (row slot `row`, partner qe, r_ij, |r_ij|^2, the radii) as contact c
  template <bool kRot, bool kTangential>
  [[gnu::always_inline]] void take(int c, int e, int row, int qe, double ex, double ey, double ez,
                                   double e2, double a_i, double a_j, const SlotView& sv,
                                   const PairList& L) {
    k[c] = e;
    p[c] = row;
    q[c] = qe;
    dx[c] = ex, dy[c] = ey, dz[c] = ez, r2[c] = e2;
    ai[c] = a_i, aj[c] = a_j, mi[c] = sv.mass[row], mj[c] = sv.mass[qe];
    const Vec3 &vi = sv.v[row], &vj = sv.v[qe];
    vx[c] = vi.x() - vj.x(), vy[c] = vi.y() - vj.y(), vz[c] = vi.z() - vj.z();
    if constexpr (kRot) {
      const Vec3 &wi = sv.w[row], &wj = sv.w[qe];
      wx[c] = a_i * wi.x() + a_j * wj.x();
      wy[c] = a_i * wi.y() + a_j * wj.y();
      wz[c] = a_i * wi.z() + a_j * wj.z();
    }
    if constexpr (kTangential) {
      const Vec3& h = L.hist[e];
      xix[c] = h.x(), xiy[c] = h.y(), xiz[c] = h.z();
    }
  }

  template <bool kRot, bool kTangential>
  void evaluate(const Model& m, double dt) {
    if (m.contact.hertz_material)
      evaluate<kRot, kTangential, true>(m.contact, dt);
    else
      evaluate<kRot, kTangential, false>(m.contact, dt);
  }

  // with 4-wide vectors where the processor has them (chosen at load time; gcc: clang
  // has no clones of templates); IEEE arithmetic without fused multiply-adds either
  // way, so both give the same bits
  template <bool kRot, bool kTangential, bool kHertz>
  MAGFILT_VECTOR_CLONES void evaluate(const ContactModel& cm, double dt) {
    const int n = count;
    for (int c = 0; c < n; ++c) {
      const double rr = std::sqrt(r2[c]);
      const double rc = ai[c] + aj[c], msum = mi[c] + mj[c];
      // one division for 1/r and 1/(m_i + m_j)(a_i + a_j)
      const double t = 1.0 / (rr * msum * rc);
      const double inv_r = msum * rc * t, inv_den = rr * t;
      const double ux = dx[c] * inv_r, uy = dy[c] * inv_r, uz = dz[c] * inv_r;
      const double lam = rc - rr;
      const double m_eff = mi[c] * mj[c] * rc * inv_den;    // m_i m_j / (m_i + m_j)
      const double r_eff = ai[c] * aj[c] * msum * inv_den;  // a_i a_j / (a_i + a_j)
      // relative velocity of the contact points: v_i - v_j + w_i x (-a_i n) - w_j x (a_j n)
      double ox = vx[c], oy = vy[c], oz = vz[c];
      if constexpr (kRot) {
        ox += uy * wz[c] - uz * wy[c];
        oy += uz * wx[c] - ux * wz[c];
        oz += ux * wy[c] - uy * wx[c];
      }
      const double vn = ox * ux + oy * uy + oz * uz;
      const laws::ContactCoeffs q = laws::contact_coeffs<kHertz>(cm, lam, m_eff, r_eff);
      const double f = laws::normal_force(q, vn);
      r[c] = rr, nx[c] = ux, ny[c] = uy, nz[c] = uz, overlap[c] = lam, fn[c] = f;
      if constexpr (kTangential) {
        const laws::TangentialTrial tt =
            laws::tangential_trial(q, ux, uy, uz, ox, oy, oz, vn, xix[c], xiy[c], xiz[c], dt);
        ftx[c] = tt.fx, fty[c] = tt.fy, ftz[c] = tt.fz, fsq[c] = tt.f_sq;
        sx[c] = tt.xx, sy[c] = tt.xy, sz[c] = tt.xz;
        vtx[c] = tt.vtx, vty[c] = tt.vty, vtz[c] = tt.vtz;
        kt[c] = q.k_t, eta_t[c] = q.eta_t;
      }
    }
    // the few sliding contacts one by one, then the results packed as the terms read them
    // (scalar stores: a vector built from the arrays' scalars goes through the stack)
    for (int c = 0; c < n; ++c) {
      const double f = fn[c];
      f_normal[c].x() = f * nx[c], f_normal[c].y() = f * ny[c], f_normal[c].z() = f * nz[c];
      if constexpr (kTangential) {
        if (laws::slides(cm, f, fsq[c])) {
          laws::TangentialTrial tt{vtx[c], vty[c], vtz[c], sx[c],  sy[c],
                                   sz[c],  ftx[c], fty[c], ftz[c], fsq[c]};
          laws::slide(cm, laws::ContactCoeffs{0, 0, kt[c], eta_t[c]}, f, tt);
          ftx[c] = tt.fx, fty[c] = tt.fy, ftz[c] = tt.fz;
          sx[c] = tt.xx, sy[c] = tt.xy, sz[c] = tt.xz;
        }
        Vec3& t = f_tangential[c];
        t.x() = ftx[c], t.y() = fty[c], t.z() = ftz[c];
        if constexpr (kRot) {
          Vec3& q = n_cross_ft[c];
          q.x() = ny[c] * ftz[c] - nz[c] * fty[c];
          q.y() = nz[c] * ftx[c] - nx[c] * ftz[c];
          q.z() = nx[c] * fty[c] - ny[c] * ftx[c];
        }
        Vec3& x = spring[c];
        x.x() = sx[c], x.y() = sy[c], x.z() = sz[c];
      }
    }
  }
};

}  // namespace magfilt::terms
