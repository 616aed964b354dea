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
  // kAligned: fixed moments along the field (dipole_force_aligned, the scalar moments);
  // else the general law on the moment vectors. one square root and one division a pair.
  template <bool kAligned>
  static void far_rows(const Model& m, State& s) {
    const PairList& L = s.far;
    const double rs2 = m.dipole_split * m.dipole_split;
    const double rc2 = m.dipole_cutoff * m.dipole_cutoff;
    const Vec3 e = m.mag.dir;
    std::fill(s.f_far.begin(), s.f_far.end(), Vec3::Zero());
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
      for (int k = first; k < L.offset[i + 1]; ++k) {
        const int j = L.j[k];
        const Vec3 d = xi - s.x[j] - Vec3(L.sx[k] * m.lx, L.sy[k] * m.ly, 0.0);
        const double r2 = d.squaredNorm();
        if (r2 < rs2 || r2 >= rc2) continue;
        const double inv_r = 1.0 / std::sqrt(r2);
        Vec3 f;
        if constexpr (kAligned)
          f = laws::dipole_force_aligned(e, aligned_k(m, mom_i, s.props.moment[j]), d, inv_r);
        else
          f = laws::dipole_force_r(mi, s.m[j], d, inv_r);
        fi += f;
        s.f_far[j] -= f;
      }
      s.f_far[i] += fi;
    }
  }
};

}  // namespace magfilt::terms
