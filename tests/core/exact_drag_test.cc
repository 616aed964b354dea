// exact_drag_test.cc: velocity Verlet with the Stokes drag integrated exactly over the step
// (numerics.drag_update EXACT, docs/physics.md §5.4). A sphere settling from rest under
// gravity, buoyancy and drag follows v(t) = v_t (1 - e^{-t/tau_p}) and its integral to
// round-off at any dt (10 tau_p included), where the drag among the forces errs as dt^2;
// the relaxation map is e^{-dt/tau}; a damped spring with drag stays stable up to the
// contact limit for any tau_p; fine particles get their dt from the contact, not the drag;
// a fine sphere lands on the filter medium at steps far above tau_p and comes to rest at
// the static overlap of its buoyant weight; the multistep schemes and Euler reject EXACT.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "core/api.h"
#include "core/laws/constants.h"
#include "core/laws/contact.h"
#include "core/model/compile.h"
#include "core/model/time_scales.h"
#include "core/step/integrate.h"
#include "core/step/particle_order.h"
#include "core/step/step.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

constexpr double kD = 10e-6, kRho = 1500, kRhoL = 998, kEta = 1e-3, kG = 9.81;
constexpr double kZ0 = 5e-4;
const double kTau = kRho * kD * kD / (18 * kEta);                    // 8.3e-6 s
const double kVt = (kRho - kRhoL) * kG * kD * kD / (18 * kEta);      // 2.7e-5 m/s
const double kUlpZ0 = kZ0 * std::numeric_limits<double>::epsilon();  // rounding of z

// one sphere at rest mid-height in quiescent water; a contact soft enough (f_max 1e-13 N)
// that its limit lies above 10 tau_p: the sphere never touches anything here
v1::Scene settling(v1::DragUpdate update, double dt) {
  v1::Scene sc;
  sc.set_name("stokes settling, exact drag");
  auto* d = sc.mutable_domain();
  d->set_lx_m(1e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-3);
  sc.mutable_fluid()->set_viscosity_pa_s(kEta), sc.mutable_fluid()->set_density_kg_m3(kRhoL);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(kRho), p->set_diameter_m(kD);
  auto* q = p->add_explicit_();
  q->set_x_m(5e-5), q->set_y_m(5e-5), q->set_z_m(kZ0);
  sc.mutable_contact()->set_stiffness_model(v1::FORCE_EQUILIBRIUM),
      sc.mutable_contact()->set_f_max_n(1e-13);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_numerics()->set_drag_update(update);
  sc.mutable_numerics()->set_dt_s(dt);
  sc.mutable_stop()->set_end_time_s(1);
  return sc;
}

struct Errors {
  double v = 0, z = 0;  // largest |v - exact| [m/s] and |z - exact| [m] over the steps
  int steps = 0;
};

// steps to t_end against v(t) = -v_t (1 - e^{-t/tau}), z(t) = z0 - v_t (t - tau (1 - e^{-t/tau}))
Errors settling_errors(v1::DragUpdate update, double dt, double t_end) {
  const Model m = compile(settling(update, dt));
  EXPECT_EQ(m.exact_drag, update == v1::EXACT);
  State s = make_state(m);
  initialize(m, s);
  Errors e;
  e.steps = static_cast<int>(std::lround(t_end / dt));
  for (int k = 1; k <= e.steps; ++k) {
    step(m, s);
    const double t = k * dt, decay = -std::expm1(-t / kTau);
    e.v = std::max(e.v, std::abs(s.v[0].z() + kVt * decay));
    e.z = std::max(e.z, std::abs(s.x[0].z() - (kZ0 - kVt * (t - kTau * decay))));
  }
  return e;
}

TEST(StokesSettlingExactDrag, MatchesTheAnalyticSolutionToRoundOffAtAnyStep) {
  ASSERT_GT(compile(settling(v1::EXACT, kTau)).dt_stable, 10 * kTau);
  for (double per_tau : {0.05, 1.0, 10.0}) {
    const double dt = per_tau * kTau;
    const Errors e = settling_errors(v1::EXACT, dt, 40 * kTau);
    // round-off: a few ulps of v_t in v; z is stored at z0 ~ 5e-4 m, so each step may
    // round by ulp(z0)/2: a bound of one ulp(z0) per step
    EXPECT_LT(e.v, 1e-13 * kVt) << "dt = " << per_tau << " tau_p";
    EXPECT_LT(e.z, e.steps * kUlpZ0) << "dt = " << per_tau << " tau_p";
    testing::record_validation(
        "settling from rest, exact drag update, dt = " + std::to_string(per_tau) + " tau_p",
        "v_t (1 - exp(-t/tau_p)), largest |error|/v_t over 40 tau_p", 0, e.v / kVt, 1e-13, false,
        "-");
  }
  // the drag among the forces is rejected at dt = 10 tau_p: above its limit 2 tau_p
  const auto errors = validate_scene(settling(v1::WITH_FORCES, 10 * kTau));
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front().path, "numerics.dt_s") << errors.front().to_string();
}

TEST(StokesSettlingExactDrag, DragAmongTheForcesErrsAsDtSquaredWhereExactStaysAtRoundOff) {
  double prev = 0;
  for (double per_tau : {0.25, 0.125, 0.0625}) {
    const double dt = per_tau * kTau;
    const Errors with_forces = settling_errors(v1::WITH_FORCES, dt, 8 * kTau);
    const Errors exact = settling_errors(v1::EXACT, dt, 8 * kTau);
    // trapezoidal relaxation (1 - z/2)/(1 + z/2) against e^{-z}: error ~ z^2/12 of v_t
    EXPECT_GT(with_forces.v, 1e-4 * per_tau * per_tau * kVt) << per_tau;
    EXPECT_LT(exact.v, 1e-13 * kVt) << per_tau;
    EXPECT_LT(exact.v, 1e-6 * with_forces.v) << per_tau;
    if (prev > 0) {
      const double order = std::log2(prev / with_forces.v);
      EXPECT_NEAR(order, 2, 0.1) << "dt = " << per_tau << " tau_p: " << prev << ", "
                                 << with_forces.v;
    }
    prev = with_forces.v;
  }
}

TEST(ExactDrag, RelaxationMapIsTheExponentialAtAnyStep) {
  for (double z : {0.01, 0.5, 2.0, 10.0, 100.0}) {
    const std::complex<double> r = relaxation_root(IntegratorKind::kVelocityVerlet, true, z);
    EXPECT_NEAR(r.real(), std::exp(-z), 1e-12 + 1e-12 * std::exp(-z)) << z;
    EXPECT_NEAR(r.imag(), 0, 1e-12) << z;
    // the drag among the forces: the trapezoidal root (1 - z/2)/(1 + z/2), negative above 2
    const std::complex<double> t = relaxation_root(IntegratorKind::kVelocityVerlet, false, z);
    EXPECT_NEAR(t.real(), (1 - z / 2) / (1 + z / 2), 1e-12) << z;
  }
  EXPECT_NEAR(stable_relaxation_dt(IntegratorKind::kVelocityVerlet, false), 2, 1e-6);
  // no failure over the whole scan (to dt/tau = 10)
  EXPECT_EQ(stable_relaxation_dt(IntegratorKind::kVelocityVerlet, true), 10.0);
}

// one particle (m = 1) on a damped linear spring (omega_0 = 1, damping ratio zeta) with a
// drag of relaxation time tau, from x = 1 at rest: the largest energy over `steps`
double spring_with_drag_peak_energy(double zeta, double tau, double omega_dt, int steps) {
  Model m;
  m.n = 1;
  m.integrator = IntegratorKind::kVelocityVerlet;
  m.mass = m.inv_mass = m.radius = {1.0};
  m.on.drag = m.exact_drag = true;
  m.drag_coef = {1 / tau};
  m.dt = omega_dt;
  State s;
  for (auto* v : {&s.x, &s.v, &s.f, &s.a1, &s.a2, &s.v1, &s.v2, &s.xs, &s.vs})
    v->assign(1, Vec3::Zero());
  init_storage(m, s);
  s.x[0].x() = 1;
  s.f[0].x() = -1;  // the force of the start state
  double peak = 0.5;
  for (int k = 0; k < steps; ++k) {
    integrate_step_linear(m, s, 1.0, 2 * zeta);
    peak = std::max(peak, 0.5 * (s.x[0].squaredNorm() + s.v[0].squaredNorm()));
  }
  return peak;
}

TEST(ExactDrag, DampedSpringWithDragIsStableUpToTheContactLimitForAnyTauP) {
  // the contact limit omega_0 dt of velocity Verlet (docs/physics.md §5.2) holds with the
  // exact drag at any drag strength: from a contact much shorter than tau_p to one 1e4
  // times longer (the fine-particle case); dissipation keeps the energy at or below 1/2
  for (double e : {1.0, 0.5}) {
    const double zeta = -laws::damping_beta(e);
    const double odt = 0.999 * stable_omega_dt_zeta(IntegratorKind::kVelocityVerlet, zeta);
    for (double tau : {1e-4, 1e-2, 1.0, 1e2}) {
      const double peak = spring_with_drag_peak_energy(zeta, tau, odt, 20000);
      EXPECT_LE(peak, 0.5 * (1 + 1e-9)) << "e = " << e << ", omega_0 tau_p = " << tau;
    }
  }
}

// the quickstart cake filtration scaled to 1 um beads (box, liquid column and beads / 10)
v1::Scene fine_quickstart(v1::DragUpdate update) {
  v1::Scene sc;
  sc.set_name("fine quickstart");
  auto* d = sc.mutable_domain();
  d->set_lx_m(6e-6), d->set_ly_m(6e-6), d->set_liquid_height_m(4e-5);
  sc.mutable_fluid()->set_viscosity_pa_s(1e-3), sc.mutable_fluid()->set_density_kg_m3(998);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(2500), p->set_diameter_m(1e-6), p->set_count(150), p->set_seed(42);
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::FORCE_EQUILIBRIUM), c->set_lambda0_rel(0.01);
  c->set_restitution(0.5), c->set_max_overlap_rel(0.05);
  auto* pr = sc.mutable_process();
  pr->set_mode(v1::CONSTANT_PRESSURE), pr->set_pressure_pa(1e4);
  pr->set_medium_resistance_per_m(1e10);
  sc.mutable_numerics()->set_drag_update(update);
  sc.mutable_stop()->set_end_time_s(1), sc.mutable_stop()->set_when_surface_meets_cake(true);
  return sc;
}

TEST(ExactDrag, FineParticleTimeStepIsSetByTheContactNotTheDrag) {
  const Model with_forces = compile(fine_quickstart(v1::WITH_FORCES));
  const Model exact = compile(fine_quickstart(v1::EXACT));
  const TimeScales ts_w = time_scales(with_forces), ts_e = time_scales(exact);
  // the drag among the forces: dt/tau_p <= 2 binds before the contact
  EXPECT_EQ(ts_w.limited_by, "drag");
  EXPECT_NEAR(ts_w.dt_stable, 2 * ts_w.tau_p, 1e-6 * ts_w.tau_p);
  // exact: the contact limit, the one the drag limit hid
  EXPECT_EQ(ts_e.limited_by, "contact");
  EXPECT_TRUE(ts_e.drag_exact);
  const double contact_dt =
      stable_omega_dt_zeta(IntegratorKind::kVelocityVerlet,
                           std::sqrt(5.0 / 6.0) * std::abs(exact.contact.damping_beta)) /
      ts_e.contact_omega;
  EXPECT_NEAR(ts_e.dt_stable, contact_dt, 1e-9 * contact_dt);
  EXPECT_GT(ts_e.dt_stable, ts_w.dt_stable);
  EXPECT_EQ(exact.dt_limited_by, "contact");
  // --explain says so
  const std::string text = explain_scene(fine_quickstart(v1::EXACT), RunOptions{});
  EXPECT_NE(text.find("exact drag update"), std::string::npos) << text;
  EXPECT_NE(text.find("not a step limit"), std::string::npos) << text;
  // a dt between the two limits: rejected with the drag among the forces, accepted exact
  const double between = 0.5 * (ts_w.dt_stable + ts_e.dt_stable);
  v1::Scene sw = fine_quickstart(v1::WITH_FORCES), se = fine_quickstart(v1::EXACT);
  sw.mutable_numerics()->set_dt_s(between), se.mutable_numerics()->set_dt_s(between);
  const auto errors = validate_scene(sw);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors.front().path, "numerics.dt_s");
  EXPECT_NE(errors.front().message.find("drag"), std::string::npos) << errors.front().message;
  EXPECT_TRUE(validate_scene(se).empty());
}

TEST(ExactDrag, RejectedWithTheMultistepSchemesAndEuler) {
  for (auto integ : {v1::ABM3, v1::BEEMAN, v1::EULER}) {
    v1::Scene sc = settling(v1::EXACT, 0);
    sc.mutable_numerics()->set_integrator(integ);
    const auto errors = validate_scene(sc);
    ASSERT_FALSE(errors.empty()) << v1::Integrator_Name(integ);
    EXPECT_EQ(errors.front().path, "numerics.drag_update");
    EXPECT_NE(errors.front().message.find("VELOCITY_VERLET"), std::string::npos);
    EXPECT_NE(errors.front().message.find(v1::Integrator_Name(integ)), std::string::npos)
        << errors.front().message;
    // the drag among the forces is accepted with every scheme
    sc.mutable_numerics()->set_drag_update(v1::WITH_FORCES);
    EXPECT_TRUE(validate_scene(sc).empty()) << v1::Integrator_Name(integ);
  }
}

// a 1 um sphere from rest at z = 2 d above the filter medium, quiescent water
v1::Scene fine_landing(v1::DragUpdate update, double dt) {
  v1::Scene sc;
  sc.set_name("fine sphere landing on the medium");
  auto* d = sc.mutable_domain();
  d->set_lx_m(1e-5), d->set_ly_m(1e-5), d->set_liquid_height_m(2e-5);
  sc.mutable_fluid()->set_viscosity_pa_s(1e-3), sc.mutable_fluid()->set_density_kg_m3(998);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(2500), p->set_diameter_m(1e-6);
  auto* q = p->add_explicit_();
  q->set_x_m(5e-6), q->set_y_m(5e-6), q->set_z_m(2e-6);
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::FORCE_EQUILIBRIUM), c->set_lambda0_rel(0.01);
  c->set_restitution(0.5);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_numerics()->set_drag_update(update);
  sc.mutable_numerics()->set_dt_s(dt);
  sc.mutable_stop()->set_end_time_s(100);
  return sc;
}

TEST(ExactDrag, FineSphereLandsOnTheMediumAtStepsFarAboveTauP) {
  // dt at half the contact limit: the contact is resolved, and dt is many tau_p
  const Model probe = compile(fine_landing(v1::EXACT, 0));
  const TimeScales ts = time_scales(probe);
  const double dt = 0.5 * ts.dt_stable;
  ASSERT_GT(dt, 20 * ts.tau_p) << "the contact of this scene is not slow against the drag";
  const Model m = compile(fine_landing(v1::EXACT, dt));
  State s = make_state(m);
  initialize(m, s);
  const double a = m.radius[0], z0 = s.x[0].z(), tau = ts.tau_p;
  const double w = (m.rho_s - m.rho_l) * phys::sphere_volume(2 * a) * kG;  // buoyant weight
  const double v_t = w / m.drag_coef[0];
  // free fall: the analytic settling until the sphere reaches the medium
  double worst_free = 0, lowest = z0;
  const double t_land = (z0 - a) / v_t;
  const int steps = static_cast<int>(3 * t_land / dt);
  for (int k = 1; k <= steps; ++k) {
    step(m, s);
    const double t = k * dt;
    const double z_free = z0 - v_t * (t - tau * -std::expm1(-t / tau));
    if (z_free > a + 0.05 * a) worst_free = std::max(worst_free, std::abs(s.x[0].z() - z_free));
    lowest = std::min(lowest, s.x[0].z());
    ASSERT_TRUE(std::isfinite(s.x[0].z()) && std::isfinite(s.v[0].z())) << "step " << k;
  }
  EXPECT_LT(worst_free, steps * z0 * 1e-15) << "free settling, dt = " << dt / tau << " tau_p";
  // at rest on the medium at the static overlap of its buoyant weight: k_n lambda^1.5 = W
  const double kn = laws::normal_stiffness(m.contact, a);
  const double lambda = std::pow(w / kn, 2.0 / 3.0);
  EXPECT_NEAR(a - s.x[0].z(), lambda, 1e-6 * lambda)
      << "dt = " << dt / tau << " tau_p, omega_0 dt = " << dt * ts.contact_omega;
  EXPECT_LT(std::abs(s.v[0].z()), 1e-9 * v_t);
  // landing never overshoots past the static overlap by more than the dashpot allows
  EXPECT_GT(lowest, a - 1.5 * lambda);
  testing::record_validation("fine sphere at rest on the medium, exact drag, dt = " +
                                 std::to_string(static_cast<int>(dt / tau)) + " tau_p",
                             "static overlap (W/k_n)^(2/3)", lambda, a - s.x[0].z(), 1e-6, true,
                             "m");
}

}  // namespace
}  // namespace magfilt
