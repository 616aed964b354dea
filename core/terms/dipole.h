// dipole.h: magnetic dipole-dipole force (paper eq. 7, Satoh et al. 1998, in the
// standard form; docs/physics.md "Force laws"), moments from State::m (fixed along the
// field, or the mutual-dipole model). split in time (paper 3.2, separate update
// intervals; multiple time stepping with a held far force):
//   near part, r < Model::dipole_split: in the near list, every step (this add());
//   far part, dipole_split <= r < dipole_cutoff: the full far list, each pair once,
//     every Model::dipole_far_every steps, held in between (far_pass(), State::f_far).
// both parts share the law; each pair is in exactly one of them.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/terms/pair_lanes.h"
#include "core/terms/pair_term.h"

namespace magfilt::terms {

struct MagneticDipole {
  static constexpr const char* kName = "magnetic_dipole";
  static constexpr const char* kSource = "paper eq. 7 (Satoh et al. 1998; standard form)";
  static bool active(const Model& m) { return m.on.dipole; }

  // moment of the largest particle in the applied field [A m^2]
  static double max_moment(const Model& m) {
    return m.rho_s * phys::sphere_volume(m.d_max) * m.mag.specific_m_bound;
  }
  // head-to-tail, the largest dipole force at distance r: 6 mu_0 m^2/(4 pi r^4)
  static double max_force(double mom, double r) { return laws::head_to_tail_force(mom, mom, r); }
  // the near list must hold every pair closer than the split, also the smallest pair
  static double cutoff_gap(const Model& m) {
    return m.dipole_split > 0 ? std::max(0.0, m.dipole_split - m.d_min) : 0.0;
  }
  static double cutoff(const Model& m) { return m.dipole_cutoff; }  // centre distance [m]
  static CutoffCriterion cutoff_by(const Model& m) { return m.dipole_cutoff_by; }
  static bool cutoff_capped(const Model& m) { return m.dipole_cutoff_capped; }
  // at the far cut-off (the term's reach), the largest pair's force over f_ref
  static double cutoff_error(const Model& m) {
    return max_force(max_moment(m), m.dipole_cutoff) / m.f_ref;
  }
  // head-to-tail dF/dr = 4 F/r of particles of mass `mass` at centre distance r
  static double dfdr(const Model& m, double mass, double r) {
    const double mom = mass * m.mag.specific_m_bound;
    return 4 * laws::head_to_tail_force(mom, mom, r) / r;
  }

  // the pair's prefactor 3 mu_0 |m_i| |m_j|/(4 pi) with fixed moments (all along the field)
  static double aligned_k(const Model& m, double mom_i, double mom_j) {
    return m.dipole_pair_k > 0 ? m.dipole_pair_k : laws::kDipoleForceConst * mom_i * mom_j;
  }

  // the near part: one division (1/r from the loop's r), no square root of its own
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    const double rs = c.m.dipole_split;
    if (p.r2 >= rs * rs) return;
    const double inv_r = 1.0 / p.r;  // the loop sets p.r for terms beyond contact
    if (c.m.on.mutual_dipole) {
      out.f += laws::dipole_force_r(c.slots.mom[p.p], c.slots.mom[p.q], p.d, inv_r);
    } else {
      // fixed moments along the field: |m_i| |m_j| = m_i.m_j
      const double k = c.m.dipole_pair_k > 0
                           ? c.m.dipole_pair_k
                           : laws::kDipoleForceConst * c.slots.mom[p.p].dot(c.slots.mom[p.q]);
      out.f += laws::dipole_force_aligned(c.m.mag.dir, k, p.d, inv_r);
    }
  }

  // the near part over a run of entries (terms/pair_lanes.h): where every moment is equal
  // and along the field (one prefactor, dipole_pair_k), add()'s test of the split as a
  // select in a loop that vectorizes; else add() lane by lane
  template <bool kRot>
  static void add_lanes(const PairCtx& c, PairLanes& l) {
    const Model& m = c.m;
    if (m.on.mutual_dipole || !(m.dipole_pair_k > 0))
      return add_each_lane<MagneticDipole, kRot>(c, l);
    aligned_lanes<false>(m.mag.dir.x(), m.mag.dir.y(), m.mag.dir.z(), &m.dipole_pair_k, -1.0,
                         m.dipole_split * m.dipole_split, l);
  }

  // the far part into s.f_far, each pair once (Newton's third law): the far list's rows
  // are sorted by the partner's id, so the partners of higher id are a row's tail (the
  // whole row when the list holds only those, neighbor.h far_list_is_half); a bead's own
  // periodic images pull it both ways equally (the force is odd in r_ij, equal moments)
  // and are skipped. serial, in row order: the same bits for any thread count.
  static void far_pass(const Model& m, State& s) {
    if (m.on.mutual_dipole)
      far_rows<false>(m, s);
    else
      far_rows<true>(m, s);
  }

 private:
  // laws::dipole_force_aligned(e, k_l, r_ij, 1/r) added to the force of the lanes with
  // lo2 <= r^2 < hi2 (a select, no branch), k_l = k[l] (kEach) or k[0]: the same operations
  // in the same order as the law, the same bits
  template <bool kEach>
  MAGFILT_VECTOR_CLONES static void aligned_lanes(double ex, double ey, double ez, const double* k,
                                                  double lo2, double hi2, PairLanes& l) {
    const int n = l.n;
    for (int i = 0; i < n; ++i) {
      const double inv_r = 1.0 / l.r[i];
      const double inv_r2 = inv_r * inv_r;
      const double pref = k[kEach ? i : 0] * (inv_r2 * inv_r2 * inv_r);
      const double u = ex * l.dx[i] + ey * l.dy[i] + ez * l.dz[i];
      const double tu = 2.0 * u, b = 1.0 - 5.0 * u * u * inv_r2;
      const bool in = l.r2[i] >= lo2 && l.r2[i] < hi2;
      const double fx = l.fx[i] + pref * (tu * ex + b * l.dx[i]);
      const double fy = l.fy[i] + pref * (tu * ey + b * l.dy[i]);
      const double fz = l.fz[i] + pref * (tu * ez + b * l.dz[i]);
      l.fx[i] = in ? fx : l.fx[i];
      l.fy[i] = in ? fy : l.fy[i];
      l.fz[i] = in ? fz : l.fz[i];
    }
  }

  // kAligned: fixed moments along the field (dipole_force_aligned, the scalar moments);
  // else the general law on the moment vectors. one square root and one division a pair.
  // a row's entries in lanes (terms/pair_lanes.h), up to kCap at a time: a pair outside
  // [split, cut-off) adds +0 to both sums, which leaves them as they are (a sum that
  // starts at +0 is never -0), so the lanes give the bits of the pairs one by one
  template <bool kAligned>
  static void far_rows(const Model& m, State& s) {
    const PairList& L = s.far;
    const double rs2 = m.dipole_split * m.dipole_split;
    const double rc2 = m.dipole_cutoff * m.dipole_cutoff;
    const Vec3 e = m.mag.dir;
    const bool one_k = m.dipole_pair_k > 0;
    std::fill(s.f_far.begin(), s.f_far.end(), Vec3::Zero());
    PairLanes l;
    alignas(64) double k[PairLanes::kCap];
    // rows by particle id, and a row's entries sorted by the partner's id: the same
    // additions in the same order in any storage order (core/step/particle_order.h)
    const int* row = L.j.data();
    for (int id = 0; id < m.n; ++id) {
      const int i = s.index_of[id];
      const int first =
          static_cast<int>(std::upper_bound(row + L.offset[i], row + L.offset[i + 1], id,
                                            [&](int pid, int j) { return pid < s.id[j]; }) -
                           row);
      const Vec3 xi = s.x[i], mi = s.m[i];
      const double mom_i = s.props.moment[i];
      Vec3 fi = Vec3::Zero();
      for (int k0 = first; k0 < L.offset[i + 1]; k0 += PairLanes::kCap) {
        l.n = std::min(PairLanes::kCap, L.offset[i + 1] - k0);
        for (int c = 0; c < l.n; ++c) {
          const int j = L.j[k0 + c];
          const Vec3 d = xi - s.x[j] - Vec3(L.sx[k0 + c] * m.lx, L.sy[k0 + c] * m.ly, 0.0);
          l.q[c] = j;
          l.dx[c] = d.x(), l.dy[c] = d.y(), l.dz[c] = d.z();
          l.r2[c] = d.squaredNorm();
          l.fx[c] = 0, l.fy[c] = 0, l.fz[c] = 0;
          if (kAligned && !one_k) k[c] = aligned_k(m, mom_i, s.props.moment[j]);
        }
        PairLanes::roots(l.r2, l.r, l.n);
        if constexpr (kAligned) {
          if (one_k)
            aligned_lanes<false>(e.x(), e.y(), e.z(), &m.dipole_pair_k, rs2, rc2, l);
          else
            aligned_lanes<true>(e.x(), e.y(), e.z(), k, rs2, rc2, l);
        } else {
          for (int c = 0; c < l.n; ++c) {
            if (l.r2[c] < rs2 || l.r2[c] >= rc2) continue;
            const Vec3 f = laws::dipole_force_r(mi, s.m[l.q[c]], Vec3(l.dx[c], l.dy[c], l.dz[c]),
                                                1.0 / l.r[c]);
            l.fx[c] = f.x(), l.fy[c] = f.y(), l.fz[c] = f.z();
          }
        }
        for (int c = 0; c < l.n; ++c) {
          const Vec3 f(l.fx[c], l.fy[c], l.fz[c]);
          fi += f;
          s.f_far[l.q[c]] -= f;
        }
      }
      s.f_far[i] += fi;
    }
  }
};

}  // namespace magfilt::terms
