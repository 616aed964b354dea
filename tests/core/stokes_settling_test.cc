// stokes_settling_test.cc: one particle in liquid (paper eq. 2-3, docs/physics.md
// §2.1-2.2): terminal settling speed with buoyancy, and relaxation to a uniform fluid
// velocity with tau_p = rho_s d^2/(18 eta), for every integrator.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/model/compile.h"
#include "core/step/integrate.h"
#include "core/step/step.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

constexpr double kD = 10e-6, kRho = 1500, kRhoL = 998, kEta = 1e-3, kG = 9.81;
const double kTau = kRho * kD * kD / (18 * kEta);  // 8.3e-6 s

v1::Scene scene(bool flow, double u, v1::Integrator integ) {
  v1::Scene sc;
  sc.set_name("stokes settling");
  auto* d = sc.mutable_domain();
  // the particle sits mid-height, 50 d from the medium and the liquid surface
  d->set_lx_m(1e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-3), d->set_gravity_off(flow);
  sc.mutable_fluid()->set_viscosity_pa_s(kEta), sc.mutable_fluid()->set_density_kg_m3(kRhoL);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(kRho), p->set_diameter_m(kD);
  auto* q = p->add_explicit_();
  q->set_x_m(5e-5), q->set_y_m(5e-5), q->set_z_m(5e-4);
  sc.mutable_contact()->set_stiffness_model(v1::FORCE_EQUILIBRIUM),
      sc.mutable_contact()->set_f_max_n(1e-9);
  if (flow) {
    // uniform downward flow, no cake: the fluid velocity the particle sees is -u
    sc.mutable_process()->set_mode(v1::CONSTANT_RATE);
    sc.mutable_process()->set_filtrate_velocity_m_per_s(u);
    sc.mutable_process()->set_medium_resistance_per_m(1e10);
  } else {
    sc.mutable_process()->set_mode(v1::NO_FLOW);
  }
  sc.mutable_numerics()->set_integrator(integ);
  sc.mutable_numerics()->set_dt_s(kTau / 50);
  sc.mutable_stop()->set_end_time_s(1);
  return sc;
}

// v_z(t) sampled every step up to t_end
std::vector<double> trace(const v1::Scene& sc, double t_end, double* dt) {
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  std::vector<double> v{s.v[0].z()};
  while (s.t < t_end) {
    step(m, s);
    v.push_back(s.v[0].z());
  }
  *dt = m.dt;
  return v;
}

const v1::Integrator kAll[] = {v1::VELOCITY_VERLET, v1::ABM3, v1::BEEMAN, v1::EULER};

TEST(StokesSettling, TerminalVelocityWithBuoyancy) {
  // docs/physics.md §2.2: v_t = (rho_s - rho_l) g d^2/(18 eta) (no added mass, no basset force in
  // the model)
  const double v_t = (kRho - kRhoL) * kG * kD * kD / (18 * kEta);
  for (auto integ : kAll) {
    double dt = 0;
    const auto v = trace(scene(false, 0, integ), 30 * kTau, &dt);
    // after 30 tau the transient is e^-30 = 1e-13; a fixed point of every scheme is
    // the exact terminal speed, so only rounding remains: 1e-9 relative
    EXPECT_NEAR(-v.back(), v_t, 1e-9 * v_t) << v1::Integrator_Name(integ);
    testing::record_validation(
        std::string("terminal settling velocity, ") + v1::Integrator_Name(integ),
        "Stokes: (rho_s - rho_l) g d^2/(18 eta)", v_t, -v.back(), 1e-9, true, "m/s");
  }
}

TEST(StokesSettling, RelaxesToFluidVelocityWithTauP) {
  const double u = 1e-3;
  for (auto integ : kAll) {
    double dt = 0;
    const auto v = trace(scene(true, u, integ), 5 * kTau, &dt);
    // exponential fit: least squares of ln(1 - v/(-u)) against t over 0.5..4 tau
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      const double t = k * dt;
      if (t < 0.5 * kTau || t > 4 * kTau) continue;
      const double y = std::log(1 - v[k] / -u);
      sx += t, sy += y, sxx += t * t, sxy += t * y, ++n;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double tau = -1 / slope;
    // dt = tau/50: euler's per-step factor 1 - z vs e^-z gives tau error ~ z/2 = 1%;
    // the second/third order schemes ~ z^2/12 = 3e-5. tolerance 1.5% (euler), 2e-4 else
    const double tol = integ == v1::EULER ? 1.5e-2 : 2e-4;
    EXPECT_NEAR(tau, kTau, tol * kTau) << v1::Integrator_Name(integ);
    EXPECT_NEAR(v.back(), -u * (1 - std::exp(-5.0)), 5e-3 * u) << v1::Integrator_Name(integ);
    testing::record_validation(std::string("drag relaxation time, ") + v1::Integrator_Name(integ),
                               "docs/physics.md §2.2: tau_p = rho_s d^2/(18 eta), exponential fit",
                               kTau, tau, tol, true, "s");
  }
}

}  // namespace
}  // namespace magfilt
