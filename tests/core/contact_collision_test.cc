// contact_collision_test.cc: head-on collisions, particle-particle and particle-wall
// (paper eq. 9-11, docs/physics.md §4): rebound restitution = requested e and the
// contact time = hertz (e = 1) or the damped model's duration (e < 1), for both
// stiffness models. the reference for e < 1 is an RK4 integration of the scalar ODE.
#include <gtest/gtest.h>

#include <numbers>

#include <cmath>
#include <string>

#include "core/model/compile.h"
#include "core/step/step.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

constexpr double kD = 10e-6, kRho = 1500, kE = 1e9, kNu = 0.3, kV = 0.01;
constexpr double kFmax = 1e-4, kLam0Rel = 0.01;

struct Collision {
  double e = 0;          // measured restitution
  double t_contact = 0;  // measured contact duration [s]
};

// reduced mass and radius, and the normal stiffness of the contact
struct Pair {
  double m_eff, r_eff, kn;
};
Pair pair_of(bool wall, bool hertz) {
  const double m = kRho * std::numbers::pi * kD * kD * kD / 6, a = kD / 2;
  Pair p{wall ? m : m / 2, wall ? a : a / 2, 0};
  const double e_star = kE / (2 * (1 - kNu * kNu));  // identical materials (compile.cc)
  p.kn = hertz ? (4.0 / 3.0) * e_star * std::sqrt(p.r_eff) : kFmax / std::pow(kLam0Rel * kD, 1.5);
  return p;
}

// independent reference: m* x'' = -k x^1.5 - eta(x) x', eta = 2 sqrt(5/6)|beta|
// sqrt(1.5 m* k sqrt(x)) (docs/physics.md §4.3), x(0) = 0, x'(0) = v; RK4 with 2e5 steps per
// contact.
Collision reference(const Pair& p, double e, double v) {
  const double le = std::log(e),
               beta = std::abs(le) / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
  auto acc = [&](double x, double xd) {
    if (x <= 0) return 0.0;
    const double eta =
        2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(1.5 * p.m_eff * p.kn * std::sqrt(x));
    return (-p.kn * std::pow(x, 1.5) - eta * xd) / p.m_eff;
  };
  const double t_est = 3.3 * std::pow(p.m_eff / p.kn, 0.4) * std::pow(v, -0.2);
  const double h = t_est / 2e5;
  double x = 0, xd = v, t = 0;
  for (;;) {
    const double k1x = xd, k1v = acc(x, xd);
    const double k2x = xd + h / 2 * k1v, k2v = acc(x + h / 2 * k1x, xd + h / 2 * k1v);
    const double k3x = xd + h / 2 * k2v, k3v = acc(x + h / 2 * k2x, xd + h / 2 * k2v);
    const double k4x = xd + h * k3v, k4v = acc(x + h * k3x, xd + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = xd + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (t > 0 && xn <= 0) return {-vn / v, t + h * x / (x - xn)};
    x = xn, xd = vn, t += h;
  }
}

v1::Scene scene(bool wall, bool hertz, double e, double dt,
                IntegratorKind kind = IntegratorKind::kVelocityVerlet) {
  v1::Scene sc;
  sc.set_name(wall ? "particle-wall collision" : "two-particle collision");
  auto* d = sc.mutable_domain();
  d->set_lx_m(2e-4), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-4), d->set_gravity_off(true);
  sc.mutable_fluid()->set_no_drag(true);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(kRho), p->set_diameter_m(kD);
  const double gap = 20 * dt * 2 * kV;  // contact after ~20 steps
  if (wall) {
    auto* q = p->add_explicit_();
    q->set_x_m(5e-5), q->set_y_m(5e-5), q->set_z_m(kD / 2 + gap / 2), q->set_vz_m_per_s(-kV);
  } else {
    for (int s : {-1, 1}) {
      auto* q = p->add_explicit_();
      q->set_x_m(1e-4 + s * (kD + gap) / 2), q->set_y_m(5e-5), q->set_z_m(5e-5);
      q->set_vx_m_per_s(-s * kV);
    }
  }
  auto* c = sc.mutable_contact();
  c->set_restitution(e);
  if (hertz) {
    c->set_stiffness_model(v1::HERTZ_MATERIAL), c->set_youngs_modulus_pa(kE),
        c->set_poisson_ratio(kNu);
  } else {
    c->set_stiffness_model(v1::FORCE_EQUILIBRIUM), c->set_f_max_n(kFmax),
        c->set_lambda0_rel(kLam0Rel);
  }
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_numerics()->set_dt_s(dt);
  sc.mutable_numerics()->set_integrator(kind == IntegratorKind::kAbm3     ? v1::ABM3
                                        : kind == IntegratorKind::kBeeman ? v1::BEEMAN
                                        : kind == IntegratorKind::kEuler  ? v1::EULER
                                                                          : v1::VELOCITY_VERLET);
  sc.mutable_stop()->set_end_time_s(1);
  return sc;
}

// runs the compiled scene through the real step sequence until the contact has opened;
// crossing times of the gap interpolated linearly between steps
Collision simulate(const v1::Scene& sc, bool wall, double* ke_ratio = nullptr) {
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  const double ke0 = kinetic_energy(m, s);
  auto gap = [&] {
    return wall ? s.x[0].z() - m.radius[0] : (s.x[1] - s.x[0]).norm() - 2 * m.radius[0];
  };
  auto vn = [&] { return wall ? -s.v[0].z() : s.v[0].x() - s.v[1].x(); };  // approach speed
  const double v_in = vn();
  double g_prev = gap(), t_in = -1, t_out = -1;
  while (s.step < 1000000) {
    step(m, s);
    const double g = gap();
    if (t_in < 0 && g < 0) t_in = s.t - m.dt * (-g) / (g_prev - g);
    if (t_in >= 0 && g >= 0) {
      t_out = s.t - m.dt * g / (g - g_prev);
      break;
    }
    g_prev = g;
  }
  step(m, s);  // free flight: the velocity no longer changes
  if (ke_ratio) *ke_ratio = kinetic_energy(m, s) / ke0;
  return {-vn() / v_in, t_out - t_in};
}

struct Case {
  bool wall;
  bool hertz;
};
class Collisions : public ::testing::TestWithParam<Case> {};

std::string label(const Case& c) {
  return std::string(c.wall ? "particle-wall" : "two-particle") +
         (c.hertz ? ", HERTZ_MATERIAL" : ", FORCE_EQUILIBRIUM");
}

TEST_P(Collisions, ElasticContactTimeIsHertz) {
  const Case c = GetParam();
  const Pair p = pair_of(c.wall, c.hertz);
  const double v = c.wall ? kV : 2 * kV;
  // docs/physics.md §4.6: t_H = 2.868 (m*^2/(R* E*^2 v))^(1/5) with E* = 3 k_n/(4 sqrt(R*)) (= E*
  // for hertz)
  const double e_star = 3 * p.kn / (4 * std::sqrt(p.r_eff));
  const double t_h = 2.868 * std::pow(p.m_eff * p.m_eff / (p.r_eff * e_star * e_star * v), 0.2);
  const Collision got = simulate(scene(c.wall, c.hertz, 1.0, t_h / 500), c.wall);
  // 2.868 is rounded to 4 digits (3.5e-4); the step resolves the contact to ~(dt/t_H)^2
  // plus the linear interpolation of the crossings: 1e-3 relative
  EXPECT_NEAR(got.t_contact, t_h, 1e-3 * t_h) << label(c);
  EXPECT_NEAR(got.e, 1.0, 1e-4) << label(c);  // verlet: energy error O(dt^2) ~ 1e-5
  testing::record_validation("elastic contact time, " + label(c),
                             "docs/physics.md §4.6: Hertz t_H = 2.868 (m*^2/(R* E*^2 v))^(1/5)",
                             t_h, got.t_contact, 1e-3, true, "s");
}

TEST_P(Collisions, RestitutionAndDampedContactTime) {
  const Case c = GetParam();
  const Pair p = pair_of(c.wall, c.hertz);
  const double v = c.wall ? kV : 2 * kV;
  for (double e : {0.9, 0.5, 0.2}) {
    const Collision ref = reference(p, e, v);
    // the ODE reference itself returns the requested e (the antypov-elliott mapping is
    // exact for the unclamped law): RK4 at 2e5 steps is accurate to ~1e-8
    EXPECT_NEAR(ref.e, e, 1e-6) << "reference ODE, e = " << e;
    const Collision got = simulate(scene(c.wall, c.hertz, e, ref.t_contact / 500), c.wall);
    // velocity verlet takes the damping at the half-step velocity: first order in the
    // damping, measured error ~ 0.5 dt/t_c in e (1e-3 at 500 steps per contact); 2e-3
    EXPECT_NEAR(got.e, e, 2e-3) << label(c) << ", e = " << e;
    EXPECT_NEAR(got.t_contact, ref.t_contact, 2e-3 * ref.t_contact) << label(c) << ", e = " << e;
    testing::record_validation(
        "rebound restitution e = " + std::to_string(e).substr(0, 3) + ", " + label(c),
        "requested e (docs/physics.md §4.3: Tsuji damping, Antypov & Elliott mapping)", e, got.e,
        2e-3, false, "-");
    testing::record_validation(
        "damped contact time e = " + std::to_string(e).substr(0, 3) + ", " + label(c),
        "RK4 of m* x'' = -k x^1.5 - eta(x) x'", ref.t_contact, got.t_contact, 2e-3, true, "s");
  }
}

INSTANTIATE_TEST_SUITE_P(All, Collisions,
                         ::testing::Values(Case{false, true}, Case{false, false}, Case{true, true},
                                           Case{true, false}),
                         [](const auto& info) {
                           return std::string(info.param.wall ? "Wall" : "Pair") +
                                  (info.param.hertz ? "Hertz" : "ForceEquilibrium");
                         });

// the clamp decision (contact.h): with F_n clamped at >= 0 the same mapping misses e.
TEST(ContactRestitution, ClampingTheNormalForceBreaksTheMapping) {
  const Pair p = pair_of(false, true);
  const double e = 0.5, le = std::log(e),
               beta = -le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
  // semi-implicit RK-free check: velocity verlet with 1e5 steps on the clamped law
  double x = 0, xd = 2 * kV;
  const double h = reference(p, e, 2 * kV).t_contact / 1e5;
  auto acc = [&](double xx, double vv) {
    if (xx <= 0) return 0.0;
    const double eta =
        2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(1.5 * p.m_eff * p.kn * std::sqrt(xx));
    return std::min(0.0, -p.kn * std::pow(xx, 1.5) - eta * vv) / p.m_eff;
  };
  double a = acc(x, xd);
  for (int i = 0; i < 10000000; ++i) {
    xd += h / 2 * a, x += h * xd, a = acc(x, xd), xd += h / 2 * a;
    if (i > 10 && x <= 0) break;
  }
  // clamped: e = 0.550 (own RK4); far outside any integration error of 1e5 steps
  EXPECT_GT(-xd / (2 * kV), e + 0.03);
}

}  // namespace
}  // namespace magfilt
