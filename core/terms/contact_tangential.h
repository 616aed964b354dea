// contact_tangential.h: tangential contact, spring + dashpot with a Coulomb slider
// (paper eq. 12-16, eq. 13 units corrected; docs/physics.md "Force laws"). one spring per
// contact (the near list's history, seen from the row particle); dropped when the
// contact opens. active with friction.
#pragma once

#include "core/terms/pair_term.h"

namespace magfilt::terms {

struct ContactTangential {
  static constexpr const char* kName = "tangential_coulomb";
  static constexpr const char* kSource = "paper eq. 12-16 (eq. 13 units corrected)";
  static bool active(const Model& m) { return m.on.tangential; }
  static double cutoff_gap(const Model&) { return 0; }
  static double cutoff(const Model&) { return 0; }  // centre distance [m], 0 = contact only
  static double cutoff_error(const Model&) { return 0; }

  // after ContactNormal (reads its kinematics and normal force)
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    Vec3& xi = c.hist[p.k];
    if (!p.touching) {
      if (c.commit) xi.setZero();
      return;
    }
    const Vec3 ft = laws::tangential_force(c.m.contact, p.kin, p.fn, c.dt, xi, c.commit);
    out.f += ft;
    if constexpr (kRot) out.c += p.kin.n.cross(ft);
  }
};

}  // namespace magfilt::terms
