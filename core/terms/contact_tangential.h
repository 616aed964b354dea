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
  static constexpr const char* kSource = "paper eq. 12-16 (eq. 13 units corrected)";
  static bool active(const Model& m) { return m.on.tangential; }
  static double cutoff_gap(const Model&) { return 0; }
  static double cutoff(const Model&) { return 0; }  // centre distance [m], 0 = contact only
  static double cutoff_error(const Model&) { return 0; }

  // after ContactNormal (which marks the entry touching)
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    Vec3& xi = c.hist[p.k];
    if (!p.touching) {
      // an open entry's spring is mostly zero already: no store then
      if (c.commit && (xi.x() != 0 || xi.y() != 0 || xi.z() != 0)) xi.setZero();
      return;
    }
    const ContactBatch& b = *c.contacts;
    const int i = p.contact;
    out.f += b.f_tangential[i];
    if constexpr (kRot) out.c += b.n_cross_ft[i];
    if (c.commit) xi = b.spring[i];
  }
};

}  // namespace magfilt::terms
