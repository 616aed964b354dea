// time_scales.h: what the scene's own physics says about forces, cut-offs, the time
// step and the update intervals ("model no more than a scene needs").
#pragma once

#include <string>

#include "core/model/model.h"

namespace magfilt {

// velocity of the first filtrate, dp/(eta R_m) (or the set rate); 0 without flow [m/s].
double initial_filtrate_velocity(const Model& m);

// reference force of the scene: the larger of the drag at the initial filtrate velocity
// and the buoyant weight of a mean particle; cut-offs keep pair forces below
// force_tolerance times it [N].
double reference_force(const Model& m);

// F_max of paper eq. 10 when the scene leaves it 0: the load a bottom contact carries
// when a whole column of particles is pressed down by drag or weight [N].
double estimate_max_contact_force(const Model& m);

// characteristic impact speed: filtrate velocity, settling speed or initial speed [m/s].
double impact_speed(const Model& m);

// cut-offs of the long-range terms from the force tolerance; sets m.near_gap, m.far_gap,
// m.dipole_cutoff. the dipole cut-off is capped at this many mean diameters (the far list
// then holds ~ phi (2 x cap)^3 neighbours per particle); beyond the cap the error at the
// cut-off exceeds the tolerance and is reported so (m.dipole_cutoff_capped).
inline constexpr double kDipoleCutoffCapDiameters = 10;
void derive_cutoffs(Model& m);

// m.near_gap: the largest cutoff_gap() of the active pair terms (terms/lists.h).
void update_near_gap(Model& m);

// multiple time stepping of the dipole (paper 3.2), after dt: the split distance
// m.dipole_split, the far interval m.dipole_far_every (`every` > 0: the user's) and its
// error bound m.dipole_far_error; widens the near list to the split (time_scales.cc).
void derive_far_interval(Model& m, int every);

struct TimeScales {
  double contact_omega =
      0;  // omega_0 = sqrt(1.5 k_n sqrt(lambda_max)/m*) [1/s] (docs/physics.md §4.2)
  double lambda_max = 0;     // expected largest overlap [m]
  double tau_p = 0;          // drag response time rho_s d^2/(18 eta) [s] (docs/physics.md §2.2)
  double colloid_omega = 0;  // largest restoring DLVO stiffness -dF/dh > 0 over h >= h_min [1/s]
  double vdw_omega = 0;      // sqrt(|dF/dh|/m*) of van der Waals at h_min: anti-restoring,
                             // reported, not a stability limit (time_scales.cc) [1/s]
  double dipole_omega = 0;   // dipole force stiffness at contact [1/s]
  double dt_rayleigh = 0;    // Rayleigh time step (Hertz material only) [s]
  double dt_stable = 0;      // smallest stability limit of the chosen integrator [s]
  std::string limited_by;    // "contact", "drag", "van der Waals", ...
  std::string detail;        // the numbers behind it
};

TimeScales time_scales(const Model& m);

// update intervals in steps (paper 3.2): a user value wins; else derived from how far a
// particle moves at the impact speed in one step.
void derive_intervals(Model& m, int neighbor, int moment, int analysis, int flow);

}  // namespace magfilt
