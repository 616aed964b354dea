// explain.cc: the compiled model in words (magfilt-sim --explain): active terms with
// their cut-offs and errors, the time step and every time scale behind it, intervals,
// list sizes, memory and a rough run cost.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/api.h"
#include "core/filtration/pore_flow_scene.h"
#include "core/laws/constants.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "core/model/expected_end.h"
#include "core/model/scene_spec.h"
#include "core/model/term_registry.h"
#include "core/model/time_scales.h"
#include "core/step/integrate.h"
#include "core/terms/dipole.h"

namespace magfilt {

namespace {

// list entries per particle at number density n_p within centre distance `reach`
double entries(double n_p, double reach) {
  return n_p * 4.0 / 3.0 * phys::pi * reach * reach * reach;
}

// the split in time of the dipole term (far_interval.h): what set each value
void explain_dipole_split(const Model& m, std::ostream& o) {
  if (m.dipole_far_every <= 1) {
    o << "\n      every pair within the cut-off in the near list, every step (no held part; "
      << "k = 1 set by " << (m.far_every_by.empty() ? "the estimated work" : m.far_every_by) << ")";
    return;
  }
  o << "\n      split in time at " << m.dipole_split << " m (" << m.dipole_split / m.d_mean
    << " d, set by " << m.far_split_by << "): closer pairs in the near list every step, "
    << "farther ones every k = " << m.dipole_far_every << " steps (set by " << m.far_every_by
    << "), held in between"
    << "\n      held-force bound: the largest pair's force changes by <= " << m.dipole_far_error
    << " of the reference force over one interval (4 F/r x " << m.far_pair_speed << " m/s x k dt"
    << (m.dipole_far_error > m.force_tolerance * (1 + 1e-9)
            ? "; ABOVE numerics.force_tolerance: the user's split and k"
            : "")
    << ")"
    << "\n      far-pair speed " << m.far_pair_speed << " m/s: " << m.far_pair_speed_by
    << "\n      far list skin +" << m.far_skin_extra << " m (" << m.far_skin_extra / m.d_mean
    << " d, set by " << m.far_skin_by << ")";
}

void explain_terms(const Model& m, std::ostream& o) {
  o << "active terms (" << m.terms.size() << "):\n";
  for (const auto& t : m.terms) {
    o << "  " << t.name << "  [" << t.source << "]";
    if (t.cutoff > 0) {
      const double f = t.cutoff_error * m.f_ref;
      o << "\n      cut-off " << t.cutoff << " m centre distance (" << t.cutoff / m.d_mean
        << " d) for the largest pair, set by " << t.cutoff_by << "; its force there is "
        << t.cutoff_error << " of the reference force";
      if (m.cut.drift > 0)
        o << ", drifts a pair " << m.cutoff_drift_rel * f / m.cut.drift << " d over the run";
      if (m.cut.brownian > 0) o << ", " << f / m.cut.brownian << " x k_B T/d";
    }
    if (t.cutoff_capped) {
      const bool dip = t.name == std::string(terms::MagneticDipole::kName);
      o << "\n      CAPPED at " << (dip ? kDipoleCutoffCapDiameters : kColloidGapCapDiameters)
        << (dip ? " mean diameters centre distance" : " largest diameters surface gap") << " (the "
        << (dip ? "far" : "near")
        << " list's size): the criterion above would reach farther, so the force at the cut-off "
           "exceeds its threshold; raise numerics.force_tolerance or numerics.cutoff_drift_rel, "
           "or shorten stop.end_time_s, or accept the error shown";
    }
    if (t.every > 1) o << "\n      every " << t.every << " steps";
    if (t.name == std::string(terms::MagneticDipole::kName)) explain_dipole_split(m, o);
    o << "\n";
  }
  if (m.on.dipole) {
    const DipoleTruncation tr = dipole_truncation(m);
    o << "  dipole truncation of the whole neglected sum (1/r^4 pairs sum as 1/r_c), at the "
         "suspension's "
      << tr.number_density << " 1/m^3: <= " << tr.bound_rel
      << " of the reference force (all parallel, e.g. "
      << "chains), ~" << tr.rms_rel << " rms (uncorrelated neighbours)\n";
  }
}

// the dt_safety a derived dt used: the scene's, or the integrator's default (compile.h)
void explain_safety(const Model& m, const v1::Numerics& nu, std::ostream& o) {
  if (nu.dt_safety() > 0) {
    o << " = dt_safety " << nu.dt_safety() << " (numerics.dt_safety) x stable limit";
    return;
  }
  o << " = dt_safety " << default_dt_safety(m.integrator) << " (the "
    << integrator_name(m.integrator) << " default) x stable limit";
}

void explain_time(const Model& m, const v1::Numerics& nu, const TimeScales& ts, std::ostream& o) {
  o << "integrator: " << integrator_name(m.integrator) << "\n";
  o << "time step: " << m.dt << " s (" << m.dt_limited_by << ")";
  if (m.dt_limited_by.rfind("user", 0) != 0) explain_safety(m, nu, o);
  o << "; stable limit " << m.dt_stable << " s, limited by " << ts.limited_by << ": " << ts.detail
    << "\n";
  if (m.dt > m.dt_stable)
    o << "  WARNING: dt is above the stable limit (numerics.allow_unstable)\n";
  o << "time scales:\n";
  o << "  contact: omega_0 " << ts.contact_omega << " 1/s at expected overlap " << ts.lambda_max
    << " m (impact speed " << impact_speed(m) << " m/s, load " << estimate_max_contact_force(m)
    << " N)\n";
  if (ts.tau_p > 0) {
    o << "  drag: tau_p " << ts.tau_p << " s; ";
    if (ts.drag_exact)
      o << "exact drag update (numerics.drag_update EXACT, exponential): not a step limit; "
           "with the drag among the forces dt would be limited to "
        << ts.dt_drag << " s (dt/tau_p = " << m.dt / ts.tau_p << ")\n";
    else
      o << "drag among the forces: dt <= " << ts.dt_drag
        << " s (dt/tau_p <= " << ts.dt_drag / ts.tau_p
        << "; numerics.drag_update EXACT lifts it)\n";
  }
  if (m.on.double_layer || m.on.van_der_waals)
    o << "  colloidal: restoring DLVO stiffness omega " << ts.colloid_omega << " 1/s\n";
  if (ts.vdw_omega > 0)
    o << "  van der Waals at h_min: omega " << ts.vdw_omega
      << " 1/s (anti-restoring, force capped at the Born "
      << "minimum: not a stability limit; dt x omega = " << m.dt * ts.vdw_omega << ")\n";
  if (ts.dipole_omega > 0)
    o << "  magnetic dipoles: omega " << ts.dipole_omega << " 1/s at contact\n";
  if (ts.dt_rayleigh > 0) o << "  Rayleigh time step " << ts.dt_rayleigh << " s\n";
}

}  // namespace

std::string explain_scene(const v1::Scene& scene, const RunOptions& opts) {
  const Checked c = check_and_compile(scene);
  if (!c.model) throw std::invalid_argument(c.errors.front().to_string());
  const Model& m = *c.model;
  const TimeScales ts = time_scales(m);
  std::ostringstream o;
  o.precision(4);
  o << "scene: " << (scene.name().empty() ? "(unnamed)" : scene.name()) << "\n";
  o << "particles: " << m.n << ", d mean " << m.d_mean << " m (min " << m.d_min << ", max "
    << m.d_max << "), rho_s " << m.rho_s << " kg/m^3\n";
  o << "box: " << m.lx << " x " << m.ly << " m, liquid height " << m.liquid_height0 << " m\n";
  o << "reference force: " << m.f_ref << " N (larger of the drag at the first filtrate velocity "
    << initial_filtrate_velocity(m)
    << " m/s and the buoyant weight; the dipole contact force when both are 0)"
    << "; force tolerance " << m.force_tolerance << "\n";
  // the cut-off criteria (docs/physics.md §3.6): a pair force above any threshold is kept
  o << "cut-off criteria: pair forces are kept above the smallest of: force tolerance "
    << m.cut.tolerance << " N";
  if (m.cutoff_tolerance_only)
    o << " (numerics.cutoff_tolerance_only: no drift or Brownian criterion)";
  if (m.cut.drift > 0)
    o << ", drift " << m.cut.drift << " N (moves a pair " << m.cutoff_drift_rel << " d_min in "
      << m.end_time << " s, " << (m.cut.ballistic ? "ballistic: no drag" : "Stokes") << ")";
  if (m.cut.brownian > 0)
    o << ", Brownian k_B T/d_max " << m.cut.brownian << " N (" << m.temperature << " K)";
  o << "\n";
  o << "contact: "
    << (m.contact.hertz_material ? "Hertz from E, nu (E* = "
                                 : "force equilibrium, paper eq. 10 (F_max = ");
  if (m.contact.hertz_material)
    o << m.contact.e_star << " Pa)";
  else
    o << m.contact.f_max << " N, lambda_0 = " << m.contact.lambda0
      << " m, k_n = " << m.contact.kn_const << " N/m^1.5)";
  o << ", e = " << m.contact.restitution << ", mu_s = " << m.contact.mu_static
    << ", mu_d = " << m.contact.mu_dynamic << "\n";
  if (m.on.dipole || m.on.magnetic_external)
    o << "field: B = " << m.mag.b << " T, H = " << m.mag.h0 << " A/m, M(H) = " << m.mag.specific_m
      << " A m^2/kg, moment of a mean bead "
      << m.rho_s * phys::sphere_volume(m.d_mean) * m.mag.specific_m << " A m^2, grad|B| "
      << m.mag.grad_b << " T/m\n";
  if (m.on.mutual_dipole)
    o << "mutual moments: bounded a priori by M = " << m.mag.specific_m_bound << " A m^2/kg ("
      << m.mag.specific_m_bound / m.mag.specific_m
      << " x M(H), the middle of an infinite chain along the field); the dipole cut-off, its error "
         "and the time step use the bound; a run whose moments exceed it fails\n";
  explain_terms(m, o);
  explain_time(m, scene.numerics(), ts, o);
  o << "intervals [steps]: neighbour check " << m.every_neighbor << ", moments " << m.every_moment
    << (m.on.mutual_dipole ? "" : " (unused: no mutual dipoles)") << ", analysis "
    << m.every_analysis << ", flow " << m.every_flow << (m.on.flow ? "" : " (unused: no flow)")
    << "; sample every " << m.sample_interval << " s\n";
  const int threads = job_threads(m.threads, opts);
  o << "threads: " << threads << " (numerics.threads " << m.threads
    << ", at most cores / jobs running at once = " << job_threads(1 << 20, opts) << " here"
    << (threads < m.threads ? ": capped, no oversubscription" : "")
    << "); results are bit-identical for any count";
  if (threads > 1)
    o << (m.threads_fixed ? "; every step on them (numerics.threads_fixed)"
                          : "; used while the machine has a core free for each (counted "
                            "every 1-8 s; else one thread; numerics.threads_fixed: always)");
  o << "\n";
  o << "particle storage: " << (m.spatial_storage ? "spatial, re-sorted at list builds" : "by id")
    << " (" << m.storage_why << "); results are bit-identical in either order\n";
  o << "lists: skin " << m.skin << " m; near reach a_i + a_j + " << m.near_gap << " m";
  if (m.on.dipole) o << "; dipole reach a_i + a_j + " << m.far_gap << " m";
  o << "\n";

  // list sizes: suspension now, packed cake (solids fraction 0.6) at the end
  const double n_susp = m.n / (m.lx * m.ly * m.liquid_height0);
  const double n_cake = 0.6 / phys::sphere_volume(m.d_mean);
  const double near_reach = m.d_max + m.near_gap + m.skin, far_reach = m.d_max + m.far_gap + m.skin;
  const double near_e = std::min(entries(n_cake, near_reach), m.n - 1.0);
  const double far_e = m.on.dipole ? std::min(entries(n_cake, far_reach), 9.0 * m.n) : 0;
  const double far_e0 = m.on.dipole ? std::min(entries(n_susp, far_reach), 9.0 * m.n) : 0;
  if (m.on.dipole)
    o << "dipole list entries per particle: ~" << far_e0 << " in the suspension, up to ~" << far_e
      << " in a packed cake\n";

  const double steps = std::ceil(m.end_time / m.dt - 1e-3);
  o << "stop: end time " << m.end_time << " s = " << steps << " steps";
  if (m.max_steps > 0) o << ", max_steps " << m.max_steps;
  if (m.stop_surface_meets_cake) o << ", or when the liquid surface meets the cake";
  if (m.stop_min_rate_fraction > 0)
    o << ", or when the filtrate rate falls to " << m.stop_min_rate_fraction << " of its start";
  o << "\n";
  // the work to the expected end, not to the end_time_s bound
  const ExpectedEnd end = expected_end(m);
  o << "expected end: t = " << end.t_s << " s = " << end.steps << " steps (" << end.basis;
  if (end.basis == "surface_meets_cake" || end.basis == "min_rate")
    o << ": cake " << end.cake_height_m << " m at porosity " << kExpectedCakePorosity << ", V/A "
      << end.specific_filtrate_m << " m, Ruth's law with Kozeny-Carman alpha";
  o << ")\n";
  // half near list (each pair once); the far part every dipole_far_every steps
  const double ns = ns_per_particle_step(m, near_e, far_e);
  o << "rough wall time " << end.steps * m.n * ns * 1e-9 / threads << " s on " << threads
    << " thread(s) (at packed-cake list sizes, " << ns
    << " ns per particle-step, uncalibrated; magfilt explain calibrates on the daemon's runs)\n";

  // memory: per-particle arrays plus list entries (packed-cake sizes)
  const double per_particle =
      sizeof(Vec3) * 12.0 + sizeof(double) * 7.0 + (m.on.rotation ? 5 * sizeof(Vec3) : 0);
  const double per_entry = sizeof(int) + 2;
  const double bytes = per_particle * m.n +
                       m.n * near_e * (per_entry + (m.on.tangential ? sizeof(Vec3) : 0)) +
                       m.n * far_e * per_entry;
  o << "estimated memory: " << bytes / 1048576.0 << " MiB\n";
  // what magfiltd checks against its per-job limits (--max-job-memory-mib, --max-particle-steps)
  const ModelEstimate est = estimate_model(m);
  o << "admission estimates: " << est.memory_bytes / 1048576.0 << " MiB with the final particles, "
    << est.particle_steps << " particle-steps (" << m.n << " particles x " << est.steps
    << " steps)\n";
  // the pore-flow analysis of the final cake: its grid and cost, or off
  o << filtration::explain_pore_flow(filtration::pore_flow_setting(scene), m);
  // what the fields left at 0 stood for (their (spec) defaults)
  const std::string defaults = spec::defaults_used(scene);
  if (!defaults.empty()) o << "defaults (fields left at 0):\n" << defaults;
  return o.str();
}

}  // namespace magfilt
