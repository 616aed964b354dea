// compile.cc: scene -> model. defaults (the fields' (spec) options, core/model/scene_spec.h),
// derived time scales, the time step and its limiting scale, cut-offs from the force
// tolerance, the drift over the run and the Brownian scale, update intervals, the term list.
#include "core/model/compile.h"

#include <algorithm>
#include <cmath>

#include "core/format.h"
#include "core/laws/constants.h"
#include "core/laws/contact.h"
#include "core/laws/dipole.h"
#include "core/model/explicit_overlap.h"
#include "core/model/far_interval.h"
#include "core/model/placement.h"
#include "core/model/scene_spec.h"
#include "core/model/term_registry.h"
#include "core/model/time_scales.h"
#include "core/step/integrate.h"
#include "core/step/neighbor.h"
#include "core/step/particle_order.h"

namespace magfilt {

namespace {

double or_default(double v, double d) { return v != 0 ? v : d; }

[[noreturn]] void fail(const std::string& path, const std::string& msg) {
  throw CompileError(FieldError{path, msg});
}

// particle sizes, initial positions and velocities (paper 4.2)
// renumbers randomly placed particles in cell order; the per-particle constants move with
// their particle.
void sort_spatially(Model& m) {
  const double h = m.d_max;
  const auto nx = static_cast<int64_t>(std::max(1.0, std::ceil(m.lx / h)));
  const auto ny = static_cast<int64_t>(std::max(1.0, std::ceil(m.ly / h)));
  std::vector<int64_t> key(m.n);
  for (int i = 0; i < m.n; ++i) {
    const Vec3& x = m.x0[i];
    const auto ix = std::min<int64_t>(nx - 1, static_cast<int64_t>(x.x() / h));
    const auto iy = std::min<int64_t>(ny - 1, static_cast<int64_t>(x.y() / h));
    const auto iz = static_cast<int64_t>(x.z() / h);
    key[i] = (iz * ny + iy) * nx + ix;
  }
  std::vector<int> order(m.n);
  for (int i = 0; i < m.n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  auto permute = [&](auto& v) {
    auto copy = v;
    for (int i = 0; i < m.n; ++i) v[i] = copy[order[i]];
  };
  permute(m.x0);
  permute(m.radius);
  permute(m.mass);
  permute(m.inv_mass);
  permute(m.inv_inertia);
  permute(m.drag_coef);
}

void compile_particles(const v1::Scene& sc, Model& m, ThreadPool* pool) {
  const auto& p = sc.particles();
  m.rho_s = p.density_kg_m3();
  const double d = p.diameter_m();
  const double area = m.lx * m.ly;
  Rng rng(p.seed());
  std::vector<double> diam;
  if (p.explicit__size() > 0) {
    for (const auto& e : p.explicit_()) diam.push_back(e.diameter_m() > 0 ? e.diameter_m() : d);
  } else {
    const int n = p.count();
    const double phi = p.solids_volume_fraction();
    const SizeLaw law = p.distribution() == v1::NORMAL       ? SizeLaw::kNormal
                        : p.distribution() == v1::LOG_NORMAL ? SizeLaw::kLogNormal
                                                             : SizeLaw::kMono;
    const double sigma = law == SizeLaw::kNormal ? p.diameter_sigma_m() : p.diameter_sigma_ln();
    const double dlo = or_default(p.diameter_min_m(), d / 2),
                 dhi = or_default(p.diameter_max_m(), 2 * d);
    // from a fraction: draw until the solid volume is phi A H (placement.h), any size law
    if (n == 0 && phi > 0 && m.liquid_height0 > 0)
      diam = draw_diameters_to_volume(phi * area * m.liquid_height0, law, d, sigma, dlo, dhi, rng);
    else
      diam = draw_diameters(n, law, d, sigma, dlo, dhi, rng);
  }
  m.n = static_cast<int>(diam.size());
  double vol = 0;
  for (double di : diam) vol += phys::sphere_volume(di);
  if (m.liquid_height0 == 0) {
    const double phi = p.solids_volume_fraction();
    if (!(phi > 0))
      fail("domain.liquid_height_m", "must be > 0 (or set particles.solids_volume_fraction)");
    m.liquid_height0 = vol / (phi * area);
  }
  m.radius.resize(m.n);
  m.mass.resize(m.n);
  m.inv_mass.resize(m.n);
  m.inv_inertia.resize(m.n);
  m.drag_coef.resize(m.n);
  m.d_min = m.n ? 1e300 : d;
  m.d_max = m.n ? 0 : d;
  double dsum = 0;
  for (int i = 0; i < m.n; ++i) {
    const double di = diam[i];
    m.radius[i] = di / 2;
    m.mass[i] = m.rho_s * phys::pi * di * di * di / 6;
    m.inv_mass[i] = 1 / m.mass[i];
    m.inv_inertia[i] = 1 / (0.1 * m.mass[i] * di * di);  // sphere (docs/physics.md §4.4)
    m.drag_coef[i] = 3 * phys::pi * m.eta * di;          // paper eq. 3
    // a density in range can still underflow the mass (7e-310 kg/m^3 did, found by the
    // fuzzer): 1/m and 1/I must be numbers for the integrator
    if (!(m.mass[i] > 0 && std::isfinite(m.inv_mass[i]) && std::isfinite(m.inv_inertia[i])))
      fail("particles.density_kg_m3",
           "gives a particle of mass " + sig(m.mass[i], 3) + " kg at diameter " + sig(di, 3) +
               " m, too small to integrate (got " + sig(m.rho_s, 3) + ")");
    m.d_min = std::min(m.d_min, di);
    m.d_max = std::max(m.d_max, di);
    dsum += di;
  }
  m.d_mean = m.n ? dsum / m.n : d;

  // initial positions: explicit, or random without overlap over the suspension
  m.x0.assign(m.n, Vec3::Zero());
  m.v0.assign(m.n, Vec3::Zero());
  if (p.explicit__size() > 0) {
    for (int i = 0; i < m.n; ++i) {
      const auto& e = p.explicit_(i);
      m.x0[i] = Vec3(e.x_m(), e.y_m(), e.z_m());
      m.v0[i] = Vec3(e.vx_m_per_s(), e.vy_m_per_s(), e.vz_m_per_s());
    }
  } else {
    std::string why;
    if (!place_random(m.radius, m.lx, m.ly, m.liquid_height0, rng, m.x0, why, pool))
      fail("particles", why);
    // ids in spatial order (layers of one largest diameter, then rows, then columns: the
    // order of the step's cell lists), so that a thread's share of the particles by id is
    // also its share in space
    if (p.ids_in_cell_order()) sort_spatially(m);
  }
}

void compile_contact(const v1::Scene& sc, Model& m) {
  const auto& c = sc.contact();
  ContactModel& cm = m.contact;
  cm.restitution = spec::or_default(c, "restitution");
  cm.damping_beta = laws::damping_beta(cm.restitution);
  cm.mu_static = c.friction_static();
  cm.mu_dynamic = c.friction_dynamic();
  cm.max_overlap_rel = spec::or_default(c, "max_overlap_rel");
  m.on.tangential = cm.mu_static > 0 || cm.mu_dynamic > 0;
  m.on.rotation = c.rotation();
  const bool force_eq = c.stiffness_model() == v1::FORCE_EQUILIBRIUM ||
                        (c.stiffness_model() == v1::STIFFNESS_MODEL_UNSPECIFIED && c.f_max_n() > 0);
  cm.hertz_material = !force_eq;
  if (cm.hertz_material) {
    const double e = c.youngs_modulus_pa(), nu = c.poisson_ratio();
    // identical materials (docs/physics.md §4.2): E* = E/(2(1 - nu^2)), G* = G/(2(2 - nu)), G =
    // E/(2(1 + nu))
    cm.e_star = e / (2 * (1 - nu * nu));
    cm.g_star = e / (2 * (1 + nu)) / (2 * (2 - nu));
    laws::derive_contact_factors(cm);
  } else {
    // paper eq. 10 and 12: stiffness from force equilibrium at F_max and lambda_0
    cm.lambda0 = spec::or_default(c, "lambda0_rel") * m.d_mean;
    cm.f_max = c.f_max_n() > 0 ? c.f_max_n() : estimate_max_contact_force(m);
    cm.kn_const = cm.f_max / std::pow(cm.lambda0, 1.5);
    cm.kt_const = cm.mu_static * cm.f_max / cm.lambda0;
  }
}

void compile_colloidal(const v1::Scene& sc, Model& m) {
  const auto& d = sc.dlvo();
  m.dl = laws::DoubleLayerParams::make(d.ion_concentration_mol_m3(),
                                       int(spec::or_default(d, "valence")), d.surface_potential_v(),
                                       m.temperature, m.eps_r);
  m.on.double_layer = m.dl.C > 0;
  m.vdw.hamaker = d.hamaker_j();
  m.vdw.h_min = spec::or_default(d, "born_min_separation_m");
  m.on.van_der_waals = m.vdw.hamaker > 0;
}

void compile_magnetic(const v1::Scene& sc, Model& m) {
  const auto& g = sc.magnetic();
  MagneticModel& mm = m.mag;
  mm.b = g.b_t();
  Vec3 dir(g.dir_x(), g.dir_y(), g.dir_z());
  mm.dir = dir.norm() > 0 ? dir.normalized() : Vec3(0, 0, 1);
  mm.grad_b = g.grad_b_t_per_m();
  mm.law.kind = g.law() == v1::LANGEVIN ? laws::MagnetizationLaw::Kind::kLangevin
                : g.law() == v1::FROEHLICH_KENNELLY
                    ? laws::MagnetizationLaw::Kind::kFroehlichKennelly
                    : laws::MagnetizationLaw::Kind::kLinear;
  mm.law.chi_m = g.mass_susceptibility_m3_per_kg();
  mm.law.m_s = g.saturation_a_m2_per_kg();
  mm.h0 = mm.b / phys::mu_0;
  mm.specific_m = laws::specific_magnetization(mm.law, mm.h0);
  mm.mutual_tol = spec::or_default(g, "mutual_tolerance");
  mm.mutual_max_iter = int(spec::or_default(g, "mutual_max_iterations"));
  const bool magnetised = mm.b > 0 && mm.specific_m > 0;
  // a homogeneous field exerts no net force (eq. 4); no field, no dipoles (eq. 7)
  m.on.dipole = magnetised && m.n > 1;
  m.on.mutual_dipole = m.on.dipole && g.moment_model() == v1::MUTUAL;
  m.on.magnetic_external = magnetised && mm.grad_b != 0;
  // the moments the cut-off and time scales must cover (docs/physics.md §3.5)
  mm.specific_m_bound = mm.specific_m;
  if (m.on.mutual_dipole) {
    mm.specific_m_bound =
        laws::mutual_moment_bound(mm.law, mm.h0, m.rho_s * phys::sphere_volume(m.d_max), m.d_min);
    if (!std::isfinite(mm.specific_m_bound))
      fail("magnetic.mass_susceptibility_m3_per_kg",
           "with moment_model MUTUAL and the LINEAR law, chi_v zeta(3)/6 (d_max/d_min)^3 must be "
           "below 1 (got " +
               sig(m.rho_s * mm.law.chi_m * 1.2020569031595942 / 6 * std::pow(m.d_max / m.d_min, 3),
                   3) +
               "): a chain's moments would grow without bound; lower the susceptibility or use a "
               "saturating law (LANGEVIN, FROEHLICH_KENNELLY)");
  }
  m.moment.assign(m.n, 0.0);
  for (int i = 0; i < m.n; ++i) m.moment[i] = m.mass[i] * mm.specific_m;
}

void compile_flow(const v1::Scene& sc, Model& m) {
  const auto& p = sc.process();
  FlowModel& f = m.flow;
  f.kind = p.mode() == v1::CONSTANT_PRESSURE ? FlowKind::kConstantPressure
           : p.mode() == v1::CONSTANT_RATE   ? FlowKind::kConstantRate
           : p.mode() == v1::NO_FLOW         ? FlowKind::kNone
           : p.pressure_pa() > 0             ? FlowKind::kConstantPressure
                                             : FlowKind::kNone;
  f.dp = p.pressure_pa();
  f.r_m = p.medium_resistance_per_m();
  f.u_const = p.filtrate_velocity_m_per_s();
  f.k0 = spec::or_default(p, "kozeny_k0");
  f.tortuosity = spec::or_default(p, "tortuosity");
  f.measured_tortuosity = p.measured_tortuosity();
  f.final_tortuosity = f.kind != FlowKind::kNone || p.tortuosity_without_flow();
  m.on.flow = f.kind != FlowKind::kNone;
}

}  // namespace

// docs/performance/speed-accuracy.md "Recommendation: dt_safety", docs/physics.md §5.3: per
// integrator the largest charted dt_safety at the settling bed's chaos floor and within the
// quickstart's tolerance, at least a factor 4 below the first failed run. Being stable is not
// being accurate: Beeman's settled bed is 15x the floor at 0.2, velocity Verlet's at the floor.
double default_dt_safety(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kVelocityVerlet:
      return 0.2;
    case IntegratorKind::kAbm3:
      return 0.2;
    case IntegratorKind::kBeeman:
      return 0.1;
    case IntegratorKind::kEuler:
      return 0.2;
  }
  return 0.2;
}

int scene_threads(const v1::Scene& sc) {
  return std::max(1, static_cast<int>(spec::or_default(sc.numerics(), "threads")));
}

Model compile(const v1::Scene& sc, ThreadPool* pool) {
  Model m;
  m.lx = sc.domain().lx_m();
  m.ly = sc.domain().ly_m();
  m.liquid_height0 = sc.domain().liquid_height_m();
  m.on.gravity = !sc.domain().gravity_off();
  m.gravity = Vec3(0, 0, m.on.gravity ? -spec::or_default(sc.domain(), "gravity_m_per_s2") : 0.0);
  m.eta = spec::or_default(sc.fluid(), "viscosity_pa_s");
  m.rho_l = spec::or_default(sc.fluid(), "density_kg_m3");
  m.temperature = spec::or_default(sc.fluid(), "temperature_k");
  m.eps_r = spec::or_default(sc.fluid(), "relative_permittivity");
  m.on.drag = !sc.fluid().no_drag();
  m.seed = sc.particles().seed();

  compile_particles(sc, m, pool);
  // the analysis resolves the liquid column in layers of half a mean diameter (porosity
  // profile, cake detection; the profile is stored with the result): a 20 nm bead under
  // 1 m of liquid would be 1e8 layers, gigabytes and minutes per analysis
  constexpr double kMaxColumn = 1e6;
  if (m.liquid_height0 > kMaxColumn * m.d_mean)
    fail("domain.liquid_height_m",
         "must be at most " + sig(kMaxColumn, 3) + " mean particle diameters (" +
             sig(kMaxColumn * m.d_mean, 3) + " m): the analysis resolves half a diameter (got " +
             sig(m.liquid_height0, 3) + " m, " + sig(m.liquid_height0 / m.d_mean, 3) +
             " diameters)");
  compile_flow(sc, m);
  compile_colloidal(sc, m);
  compile_magnetic(sc, m);
  // after the pair terms: an estimated F_max includes the dipole and vdw contact loads
  compile_contact(sc, m);
  // listed particles must start in a state the run accepts (explicit_overlap.h)
  if (sc.particles().explicit__size() > 0)
    if (const auto o = worst_explicit_overlap(m, m.contact.max_overlap_rel))
      fail("particles.explicit[" + std::to_string(o->j) + "]",
           "overlaps particles.explicit[" + std::to_string(o->i) + "] by " +
               sig(o->overlap_rel, 3) +
               " of the smaller diameter; at most contact.max_overlap_rel (" +
               sig(m.contact.max_overlap_rel, 3) + ") is allowed at the start");

  // numerics: integrator, reference force, cut-offs, time step, intervals
  const auto& nu = sc.numerics();
  m.integrator = nu.integrator() == v1::ABM3     ? IntegratorKind::kAbm3
                 : nu.integrator() == v1::BEEMAN ? IntegratorKind::kBeeman
                 : nu.integrator() == v1::EULER  ? IntegratorKind::kEuler
                                                 : IntegratorKind::kVelocityVerlet;
  // the exponential drag update is written into velocity Verlet's kicks (integrate.cc,
  // docs/physics.md §5.4); the multistep schemes extrapolate the drag with the other forces
  // from their history, and explicit Euler is kept as the method that fails first
  if (nu.drag_update() == v1::EXACT && m.integrator != IntegratorKind::kVelocityVerlet)
    fail("numerics.drag_update",
         std::string("EXACT is available with numerics.integrator VELOCITY_VERLET only (got ") +
             v1::Integrator_Name(nu.integrator()) +
             "); use WITH_FORCES with this integrator, or VELOCITY_VERLET");
  m.exact_drag = nu.drag_update() == v1::EXACT && m.on.drag;
  m.allow_unstable = nu.allow_unstable();
  m.threads = scene_threads(sc);
  m.threads_fixed = nu.threads_fixed();
  // storage order (core/step/particle_order.h): AUTO re-sorts from kSpatialStorageMin on
  constexpr int kSpatialStorageMin = 1024;
  switch (nu.particle_storage()) {
    case v1::STORAGE_SPATIAL:
      m.spatial_storage = true;
      m.storage_why = "numerics.particle_storage SPATIAL";
      break;
    case v1::STORAGE_BY_ID:
      m.spatial_storage = false;
      m.storage_why = "numerics.particle_storage BY_ID";
      break;
    default:
      m.spatial_storage = m.n >= kSpatialStorageMin;
      m.storage_why = "AUTO: " + std::to_string(m.n) + (m.spatial_storage ? " >= " : " < ") +
                      std::to_string(kSpatialStorageMin) + " particles";
      break;
  }
  m.force_tolerance = spec::or_default(nu, "force_tolerance");
  m.skin = spec::or_default(nu, "skin_rel") * m.d_mean;
  m.f_ref = reference_force(m);
  // the run's upper bound in time sets the drift criterion of the cut-offs (§3.6)
  m.end_time = sc.stop().end_time_s();
  m.cutoff_drift_rel = spec::or_default(nu, "cutoff_drift_rel");
  m.cutoff_tolerance_only = nu.cutoff_tolerance_only();
  derive_cutoffs(m);

  const TimeScales ts = time_scales(m);
  m.contact_omega = ts.contact_omega;
  m.tau_p = ts.tau_p;
  m.dt_stable = ts.dt_stable;
  // an explicit numerics.dt_safety wins; 0 (unset) is the integrator's own default
  const double safety = nu.dt_safety() > 0 ? nu.dt_safety() : default_dt_safety(m.integrator);
  if (nu.dt_s() > 0) {
    m.dt = nu.dt_s();
    m.dt_limited_by = "user (numerics.dt_s)";
    if (m.dt > m.dt_stable && !m.allow_unstable)
      fail("numerics.dt_s",
           "must be <= " + sig(m.dt_stable, 3) + " s, the stability limit of " +
               integrator_name(m.integrator) + " for this scene (limited by " + ts.limited_by +
               ": " + ts.detail + ") (got " + sig(m.dt, 3) +
               "); set 0 to derive dt, or numerics.allow_unstable to study the failure");
  } else {
    m.dt = safety * m.dt_stable;
    m.dt_limited_by = ts.limited_by;
  }
  if (!(m.dt > 0 && std::isfinite(m.dt)))
    fail("numerics.dt_s",
         "the time step derived for this scene is " + sig(m.dt, 3) + " s (limited by " +
             ts.limited_by + ": " + ts.detail +
             "): the scene's numbers are out of proportion; give numerics.dt_s or correct them");

  m.stop_surface_meets_cake = sc.stop().when_surface_meets_cake();
  m.stop_min_rate_fraction = sc.stop().min_rate_fraction();
  m.max_steps = sc.stop().max_steps();
  // a run that cannot end: more steps to the end time than stop.max_steps may ever allow
  // (a time step of 1e-300 s would pass every range above and never finish)
  const double steps_max = spec::of(spec::field(*v1::Stop::descriptor(), "max_steps"))->max();
  if (m.max_steps == 0 && m.end_time / m.dt > steps_max)
    fail(nu.dt_s() > 0 ? "numerics.dt_s" : "stop.end_time_s",
         "gives " + sig(m.end_time / m.dt, 3) + " steps of " + sig(m.dt, 3) +
             " s to stop.end_time_s (" + sig(m.end_time, 3) + " s); at most " + sig(steps_max, 3) +
             " (stop.max_steps's maximum): use a larger numerics.dt_s, a shorter stop.end_time_s, "
             "or set stop.max_steps");
  m.sample_interval = or_default(nu.sample_interval_s(), m.end_time / 200);
  m.snapshot_interval = sc.output().snapshot_interval_s();
  derive_intervals(m, nu.neighbor_check_every(), nu.moment_update_every(), nu.analysis_every(),
                   nu.flow_update_every());
  derive_far_interval(m, nu.dipole_far_every(), nu.dipole_split_rel(), nu.far_list_skin_rel());
  m.terms = active_terms(m);
  return m;
}

State make_state(const Model& m) {
  State s;
  const int n = m.n;
  s.x = m.x0;
  s.v = m.v0;
  s.f.assign(n, Vec3::Zero());
  // wall tangential history: only with friction
  if (m.on.tangential) {
    s.wall_hist.assign(n, Vec3::Zero());
    s.top_hist.assign(n, Vec3::Zero());
    s.wall_touch.assign(n, 0);
  }
  if (m.on.rotation) {
    s.omega.assign(n, Vec3::Zero());
    s.torque.assign(n, Vec3::Zero());
    s.torque_set.assign(n, 0);
    s.aw1.assign(n, Vec3::Zero());
    s.aw2.assign(n, Vec3::Zero());
    s.ws.assign(n, Vec3::Zero());
  }
  if (m.on.dipole) {
    s.m.assign(n, Vec3::Zero());
    for (int i = 0; i < n; ++i) s.m[i] = m.moment[i] * m.mag.dir;
    // local fields of the mutual-dipole solve (sized once; the solver skips a mis-sized one)
    if (m.on.mutual_dipole) s.h_scratch.assign(n, Vec3::Zero());
  }
  for (auto* v : {&s.a1, &s.a2, &s.v1, &s.v2, &s.xs, &s.vs}) v->assign(n, Vec3::Zero());
  s.flow.liquid_height = m.liquid_height0;
  s.flow.pressure = m.flow.dp;
  if (m.threads > 1) s.energy_terms.reserve(2 * static_cast<size_t>(n));
  init_storage(m, s);
  reserve_lists(m, s);
  return s;
}

}  // namespace magfilt
