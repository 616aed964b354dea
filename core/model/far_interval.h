// far_interval.h: multiple time stepping of the dipole term (paper 3.2, separate update
// intervals; docs/physics.md §3.7): the relative speed a far pair can reach, the split
// distance between the near part (every step) and the far part (every k steps, held),
// the interval k, the bound on the held force's error and the far list's extra skin.
#pragma once

#include <string>

#include "core/model/model.h"

namespace magfilt {

// the largest relative speed of two particles farther apart than the split [m/s] and
// what bounds it. in a fluid each bead's velocity relaxes within tau_p to the carrier
// velocity plus its slip F/(3 pi eta d) under the non-drag forces; the slip is bounded
// by the strongest attraction one bead can feel, the end of an aligned chain at contact
// (zeta(4) = 1.0823 times the head-to-tail pair force, docs/physics.md §3.4; colloidal
// attraction at the born minimum added), and by the energy such a chain can release.
// contacts only reverse approaches (restitution <= 1). cake beads are held by their
// contacts, so a pair's carrier velocities differ by at most the first filtrate
// velocity (one bead carried, one held): v_far = u_0 + v_settle + 2 (|v_0| + v_slip).
// without drag there is no terminal speed: twice the impact speed.
struct FarPairSpeed {
  double v = 0;
  double u0 = 0, settle = 0, v0 = 0, slip = 0;  // its parts [m/s] (drag only)
  std::string why;
};
FarPairSpeed far_pair_speed(const Model& m);

// the number of far passes k a split rs allows: the held head-to-tail force of the
// largest pair changes by at most |dF/dr| v_far k dt <= force_tolerance x f_ref over one
// interval (|dF/dr| = 4F/r bounds the force's derivative in every direction and
// orientation, docs/physics.md §3.7). at least 1.
int far_interval_at(const Model& m, double v_far, double rs);

// relative cost per particle-step of a split rs, interval k and far-list skin e (near
// half-list entries every step, far full-list entries every k steps); the search below
// minimises it. the weights are the measured cost per entry
// (docs/performance/field-cost.md).
double far_split_cost(const Model& m, double rs, int k, double e);

// after dt: m.dipole_split, m.dipole_far_every, m.dipole_far_error, m.far_skin_extra and
// what set each (m.far_*_by). `every` > 0: the user's k (the split is then the smallest
// distance at which the bound holds for it); `split_rel` > 0: the user's split in mean
// diameters (k then follows from the bound); `skin_rel` > 0: the user's far-list extra
// skin in mean diameters. widens the near list to the split.
void derive_far_interval(Model& m, int every, double split_rel = 0, double skin_rel = 0);

}  // namespace magfilt
