// contact_tangential.h: tangential contact, spring + dashpot with a Coulomb slider
// (paper eq. 12-16, eq. 13 units corrected; docs/physics.md "Force laws"). one spring per
// contact (the near list's history, seen from the row particle); dropped when the
// contact opens. active with friction. evaluated ahead with the normal contact
// (terms/contact_batch.h); the term adds the result and stores the spring.
#pragma once

#include "core/terms/contact_batch.h"
#include "core/terms/pair_term.h"

namespace magfilt::terms {

struct ContactTangential {
  static constexpr const char* kName = "tangential_coulomb";
  static constexpr bool kContact = true;  // acts on touching entries only (pair_term.h)
  static constexpr const char* kSource = "paper eq. 12-16 (eq. 13 units corrected)";
  static bool active(const Model& m) { return m.on.tangential; }
  static double cutoff_gap(const Model&) { return 0; }
  static double cutoff(const Model&) { return 0; }  // centre distance [m], 0 = contact only
  static double cutoff_error(const Model&) { return 0; }

  // after ContactNormal (which marks the entry touching)
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    // an open entry's spring was dropped by the batch's scan
    if (!p.touching) return;
    const ContactBatch& b = *c.contacts;
    const int i = p.contact;
    out.f += b.f_tangential[i];
    if constexpr (kRot) out.c += b.n_cross_ft[i];
    if (c.commit) c.hist[p.k] = b.spring[i];
  }
};

}  // namespace magfilt::terms
