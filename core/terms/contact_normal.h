// contact_normal.h: soft-sphere normal contact (paper eq. 9-11; docs/physics.md "Force
// laws"): Hertz spring from E, nu or force equilibrium (eq. 10), damping from the
// restitution coefficient. always active; acts on overlap only.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/terms/pair_term.h"

namespace magfilt::terms {

struct ContactNormal {
  static constexpr const char* kName = "hertz_normal";
  static constexpr const char* kSource = "paper eq. 9-11; damping from restitution (Tsuji model)";
  static constexpr bool kAlways = true;
  static bool active(const Model&) { return true; }
  static double cutoff_gap(const Model&) { return 0; }
  static double cutoff(const Model&) { return 0; }  // centre distance [m], 0 = contact only
  static double cutoff_error(const Model&) { return 0; }

  // fills the contact kinematics for the terms after it (ContactTangential)
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    const double rc = p.ai + p.aj;
    if (p.r2 >= rc * rc) return;
    if (!(p.r > 0)) p.r = std::sqrt(p.r2);
    const Vec3 n = p.d / p.r;
    const PairSlot& si = c.hot[p.p];
    const PairSlot& sj = c.hot[p.q];
    Vec3 v_rel = si.v - sj.v;
    if constexpr (kRot) v_rel += si.w.cross(-p.ai * n) - sj.w.cross(p.aj * n);
    const double overlap = rc - p.r;
    p.touching = true;
    p.kin = laws::ContactKinematics{overlap, n, v_rel, si.mass * sj.mass / (si.mass + sj.mass),
                                    p.ai * p.aj / rc};
    p.fn = laws::normal_force(c.m.contact, p.kin);
    out.f += p.fn * n;
    out.overlap_rel = overlap / (2 * std::min(p.ai, p.aj));
  }
};

}  // namespace magfilt::terms
