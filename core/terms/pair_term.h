// pair_term.h: what a pair term is. every force between two particles (contact normal
// and tangential, double layer, van der Waals, magnetic dipole) is one small type in its
// own header under core/terms/, with
//   kName, kSource            registry name and the equation it implements
//   active(model)             whether the scene uses it (inactive terms are compiled out
//                             of the pair loop: pair_loop.cc instantiates one loop per
//                             active subset of the list in terms/lists.h)
//   cutoff_gap(model)         surface gap where its force falls to the cut-off criteria's
//                             threshold m.cut.keep [m] (docs/physics.md §3.6; 0 = contact
//                             only); the near list's reach is the largest
//   cutoff_error(model)       the largest pair's force at that gap over f_ref
//   dfdr(model, a, r)         dF/dr of two equal spheres of radius a [N/m] (time scales)
//   add<kRot>(ctx, pair, out) the force of one list entry on the row particle
//   kContact                  (optional, true) the term acts on touching entries only: it
//                             reads the contact batch (terms/contact_batch.h). the other
//                             terms act across a gap and see every entry, in lanes
//                             (terms/pair_lanes.h: add_lanes<kRot>(ctx, lanes) if the term
//                             has it, else add() lane by lane)
// and its parameters in the model. the pair loop walks the half near list once per pair
// (Newton's third law): a term returns the force on i, the loop applies -F to j.
#pragma once

#include <cmath>
#include <tuple>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt::terms {

// one near-list entry as the loop hands it to the terms (slots p, q of particles i, j).
struct Pair {
  int p = 0, q = 0, k = 0;  // row slot, partner slot, list entry
  double ai = 0, aj = 0;
  Vec3 d;                 // r_ij = x_i - (x_j + shift)
  double r2 = 0;          // |r_ij|^2
  double r = 0;           // |r_ij|: set by the loop when a term beyond contact is active, or
                          // by ContactNormal when touching
  bool touching = false;  // set by ContactNormal: a_i + a_j > r
  int contact = -1;       // set by ContactNormal when touching: the entry's index in the batch
};

// what the terms of one entry add up.
struct PairOut {
  Vec3 f = Vec3::Zero();  // force on i [N]; j receives -f
  Vec3 c = Vec3::Zero();  // n x F_t [N]: torque -a_i c on i and -a_j c on j
  double overlap = 0;     // contact overlap [m]
  double overlap_d = 1;   // the smaller diameter [m]: overlap_rel = overlap / overlap_d
};

struct ContactBatch;  // terms/contact_batch.h

// whether term T acts on touching entries only (kContact above)
template <class T>
constexpr bool contact_term() {
  if constexpr (requires { T::kContact; }) return T::kContact;
  return false;
}
// whether the terms of Tuple that act on contact only all come before the others
template <class Tuple>
constexpr bool contacts_first() {
  return []<class... T>(std::tuple<T...>*) {
    bool beyond = false, ok = true;
    ((ok = ok && !(beyond && contact_term<T>()), beyond = beyond || !contact_term<T>()), ...);
    return ok;
  }(static_cast<Tuple*>(nullptr));
}

// context of the loop: the model, the particles by slot (with their moments), the step,
// and the contacts evaluated ahead of the entries (ContactNormal, ContactTangential read
// them).
struct PairCtx {
  const Model& m;
  SlotView slots;
  Vec3* hist;  // tangential springs per entry (friction on only)
  double dt;
  bool commit;  // false: predictor evaluation, history not changed
  ContactBatch* contacts;
};

// what the two colloidal (DLVO) terms share, given the scalar force Law::force(m, a_i, a_j,
// r) [N, positive repulsive]: they act within the derived colloid gap m.colloid_gap
// (docs/physics.md "Cut-offs"), and join the DLVO stiffness scan of time_scales.cc.
template <class Law>
struct ColloidTerm {
  static constexpr bool kColloid = true;
  // centre distance of the largest pair at the cut-off gap [m]
  static double cutoff(const Model& m) { return m.d_max + m.colloid_gap; }
  // the criterion that set the shared colloidal gap, and whether the gap was capped
  static CutoffCriterion cutoff_by(const Model& m) { return m.colloid_cutoff_by; }
  static bool cutoff_capped(const Model& m) { return m.colloid_gap_capped; }
  // the largest pair's force at the cut-off gap over the reference force
  static double cutoff_error(const Model& m) {
    const double a = m.d_max / 2;
    return std::abs(Law::force(m, a, a, 2 * a + m.colloid_gap)) / m.f_ref;
  }
  // within the derived cut-off gap only (not the list's skin), so the cut-off and its
  // reported error do not depend on when the list was built
  template <bool kRot>
  [[gnu::always_inline]] static void add(const PairCtx& c, Pair& p, PairOut& out) {
    if (p.r - (p.ai + p.aj) >= c.m.colloid_gap) return;
    out.f += (Law::force(c.m, p.ai, p.aj, p.r) / p.r) * p.d;
  }
};

}  // namespace magfilt::terms
