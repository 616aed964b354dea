// contact_normal.h: soft-sphere normal contact (paper eq. 9-11; docs/physics.md "Force
// laws"): Hertz spring from E, nu or force equilibrium (eq. 10), damping from the
// restitution coefficient. always active; acts on overlap only. the law is evaluated ahead
// for a run of entries (terms/contact_batch.h, laws/contact.h); the term adds its result.
#pragma once

#include <algorithm>

#include "core/terms/contact_batch.h"
#include "core/terms/pair_term.h"

namespace magfilt::terms {

struct ContactNormal {
  static constexpr const char* kName = "hertz_normal";
  static constexpr bool kContact = true;  // acts on touching entries only (pair_term.h)
  static constexpr const char* kSource = "paper eq. 9-11; damping from restitution (Tsuji model)";
  static constexpr bool kAlways = true;
  static bool active(const Model&) { return true; }
  static double cutoff_gap(const Model&) { return 0; }
  static double cutoff(const Model&) { return 0; }  // centre distance [m], 0 = contact only
  static double cutoff_error(const Model&) { return 0; }

  // marks the entry touching for the terms after it (ContactTangential)
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    ContactBatch& b = *c.contacts;
    if (!b.at(p.k)) return;
    const int i = b.cursor++;
    p.touching = true;
    p.contact = i;
    p.r = b.r[i];
    p.aj = b.aj[i];
    out.f += b.f_normal[i];
    out.overlap = b.overlap[i];
    out.overlap_d = 2 * std::min(p.ai, p.aj);
  }
};

}  // namespace magfilt::terms
