// integrator_order_test.cc: measured order of convergence of each integrator on a
// particle under gravity + stokes drag (exact v(t) = v_t + (v0 - v_t) e^(-t/tau)), and
// the energy error of an elastic hertz collision against dt (paper 3.2, docs/physics.md §5.1).
#include <gtest/gtest.h>

#include <numbers>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/model/compile.h"
#include "core/step/step.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

constexpr double kD = 10e-6, kRho = 1500, kRhoL = 998, kEta = 1e-3, kG = 9.81;
const double kTau = kRho * kD * kD / (18 * kEta);

// |v(2 tau) - exact| for a bead launched upward at 1e-4 m/s in quiescent water
double drag_error(v1::Integrator integ, double dt) {
  v1::Scene sc;
  sc.set_name("drag + gravity convergence");
  auto* d = sc.mutable_domain();
  d->set_lx_m(1e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-3);
  sc.mutable_fluid()->set_viscosity_pa_s(kEta), sc.mutable_fluid()->set_density_kg_m3(kRhoL);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(kRho), p->set_diameter_m(kD);
  auto* q = p->add_explicit_();
  q->set_x_m(5e-5), q->set_y_m(5e-5), q->set_z_m(5e-4), q->set_vz_m_per_s(1e-4);
  sc.mutable_contact()->set_stiffness_model(v1::FORCE_EQUILIBRIUM),
      sc.mutable_contact()->set_f_max_n(1e-9);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_numerics()->set_integrator(integ), sc.mutable_numerics()->set_dt_s(dt);
  sc.mutable_stop()->set_end_time_s(1);
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  const int n = static_cast<int>(std::lround(2 * kTau / dt));
  for (int k = 0; k < n; ++k) step(m, s);
  const double v_t = -(kRho - kRhoL) * kG * kD * kD / (18 * kEta);
  const double exact = v_t + (1e-4 - v_t) * std::exp(-s.t / kTau);
  return std::abs(s.v[0].z() - exact);
}

TEST(IntegratorOrder, DragGravityConvergence) {
  struct Want {
    v1::Integrator integ;
    double order;
  };
  // nominal orders: euler 1; verlet 2 (with the drag at the new velocity, integrate.cc;
  // the plain half-step kick would be 1); beeman 3 on this linear problem (measured:
  // its AB2 velocity predictor enters the force with a dt^3 weight); abm3 3 (with the
  // heun start-up step, integrate_multistep.cc)
  for (const Want w :
       {Want{v1::EULER, 1}, Want{v1::VELOCITY_VERLET, 2}, Want{v1::BEEMAN, 3}, Want{v1::ABM3, 3}}) {
    const double e1 = drag_error(w.integ, kTau / 20), e2 = drag_error(w.integ, kTau / 40);
    const double order = std::log2(e1 / e2);
    // the observed order on halving approaches the nominal one up to O(dt/tau) = 5%
    // corrections: 0.25 either side
    EXPECT_NEAR(order, w.order, 0.25)
        << v1::Integrator_Name(w.integ) << " errors " << e1 << ", " << e2;
    testing::record_validation(
        std::string("convergence order, drag + gravity, ") + v1::Integrator_Name(w.integ),
        "nominal order of the scheme", w.order, order, 0.25, false, "-");
  }
}

// relative kinetic energy change of one elastic head-on hertz collision
double collision_energy_error(v1::Integrator integ, double steps_per_contact) {
  const double v = 0.01, m = kRho * std::numbers::pi * kD * kD * kD / 6, m_eff = m / 2,
               r_eff = kD / 4;
  const double e_star = 1e9 / (2 * (1 - 0.09));
  const double t_h = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_star * e_star * 2 * v), 0.2);
  const double dt = t_h / steps_per_contact;
  v1::Scene sc;
  sc.set_name("elastic collision energy");
  auto* d = sc.mutable_domain();
  d->set_lx_m(2e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-4), d->set_gravity_off(true);
  sc.mutable_fluid()->set_no_drag(true);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(kRho), p->set_diameter_m(kD);
  for (int sgn : {-1, 1}) {
    auto* q = p->add_explicit_();
    q->set_x_m(1e-4 + sgn * (kD + 40 * dt * v) / 2), q->set_y_m(5e-5), q->set_z_m(5e-5),
        q->set_vx_m_per_s(-sgn * v);
  }
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::HERTZ_MATERIAL), c->set_youngs_modulus_pa(1e9),
      c->set_poisson_ratio(0.3), c->set_restitution(1);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_numerics()->set_integrator(integ), sc.mutable_numerics()->set_dt_s(dt);
  // euler is unstable for an undamped contact at these steps (integrator_stability_test)
  sc.mutable_numerics()->set_allow_unstable(integ == v1::EULER);
  sc.mutable_stop()->set_end_time_s(1);
  const Model mm = compile(sc);
  State s = make_state(mm);
  initialize(mm, s);
  const double ke0 = kinetic_energy(mm, s);
  const int n = static_cast<int>(20 + 2 * steps_per_contact + 40);
  for (int k = 0; k < n; ++k) step(mm, s);
  return std::abs(kinetic_energy(mm, s) / ke0 - 1);
}

TEST(IntegratorOrder, ElasticCollisionEnergyErrorShrinksWithDt) {
  for (auto integ : {v1::VELOCITY_VERLET, v1::BEEMAN, v1::ABM3, v1::EULER}) {
    const double e1 = collision_energy_error(integ, 50), e2 = collision_energy_error(integ, 100);
    const double order = std::log2(e1 / e2);
    // energy error per collision falls at least linearly in dt for every scheme
    // (verlet/beeman/abm3 measured order ~3, euler ~1); at 100 steps per contact below
    // 1e-4 (measured 4e-7 verlet/beeman, 1e-5 abm3) and 0.2 for euler (measured +12%)
    EXPECT_GT(order, 0.8) << v1::Integrator_Name(integ) << " errors " << e1 << ", " << e2;
    EXPECT_LT(e2, integ == v1::EULER ? 0.2 : 1e-4) << v1::Integrator_Name(integ);
    std::printf(
        "energy error per elastic collision, %s: %.3g (50 steps/contact), %.3g (100), order %.2f\n",
        v1::Integrator_Name(integ).c_str(), e1, e2, order);
  }
}

}  // namespace
}  // namespace magfilt
