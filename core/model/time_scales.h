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

// the force thresholds of the cut-off criteria (docs/physics.md §3.6), for a run of
// m.end_time (the upper bound of every run: the stop conditions only end it earlier):
//   force tolerance  numerics.force_tolerance x f_ref;
//   drift            in a fluid 2 F t/(3 pi eta d_min) = cutoff_drift_rel d_min (the
//                    relative Stokes drift of the smallest pair under a constant F over
//                    the run); without drag, ballistic F t^2/m_min = cutoff_drift_rel d_min;
//   Brownian         in a fluid, k_B T/d_max (the thermal force scale of the largest bead);
// with cutoff_tolerance_only the force tolerance alone. keep = the smallest threshold.
CutoffThresholds cutoff_thresholds(const Model& m);

// the criterion in words, for --explain and the term list.
std::string cutoff_criterion_name(const Model& m, CutoffCriterion c);

// cut-offs of the long-range terms where the largest pair's force falls to
// m.cut.keep (every criterion's reach is covered); sets m.cut, m.near_gap, m.far_gap,
// m.colloid_gap, m.dipole_cutoff and which criterion set each. the dipole cut-off is capped
// at this many mean diameters (the far list then holds ~ phi (2 x cap)^3 neighbours per
// particle), the colloidal gap at this many largest diameters (the near list is used every
// step); a capped cut-off keeps the error its force there has, reported so
// (m.dipole_cutoff_capped, m.colloid_gap_capped, --explain).
inline constexpr double kDipoleCutoffCapDiameters = 10;
inline constexpr double kColloidGapCapDiameters = 2;
void derive_cutoffs(Model& m);

// m.near_gap: the largest cutoff_gap() of the active pair terms (terms/lists.h).
void update_near_gap(Model& m);

// multiple time stepping of the dipole (paper 3.2): far_interval.h.

struct TimeScales {
  double contact_omega =
      0;  // omega_0 = sqrt(1.5 k_n sqrt(lambda_max)/m*) [1/s] (docs/physics.md §4.2)
  double lambda_max = 0;  // expected largest overlap [m]
  double tau_p = 0;       // drag response time rho_s d^2/(18 eta) [s] (docs/physics.md §2.2)
  double dt_drag = 0;     // the drag relaxation limit of the integrator with the drag
                          // among the forces, stable_relaxation_dt x tau_p [s]; with the
                          // exact drag update (drag_exact) reported, not a limit (§5.4)
  bool drag_exact = false;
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
