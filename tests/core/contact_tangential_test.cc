// contact_tangential_test.cc: tangential contact (paper eq. 12-16, docs/physics.md §4.4): stick
// below mu_s F_n, slide at mu_d F_n above (evaluator), and a sphere launched sideways on the filter
// medium: with rotation it reaches rolling at v = 5/7 v0 (I = 2/5 m a^2, any mu); without rotation
// it decelerates at mu_d g'. an oblique collision of two beads keeps the angular momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/laws/contact.h"
#include "core/model/compile.h"
#include "core/step/step.h"
#include "tests/core/validation_record.h"

namespace magfilt {
namespace {

TEST(ContactTangential, SticksBelowStaticLimitSlidesAbove) {
  ContactModel c;
  c.hertz_material = false;
  c.kt_const = 100, c.mu_static = 0.5, c.mu_dynamic = 0.3;
  const laws::ContactKinematics k{1e-8, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(), 1e-12,
                                  5e-6};
  const double fn = 1e-6;
  // stick: spring 0.9 mu_s F_n, no motion -> F_t = -k_t xi exactly, history kept
  Eigen::Vector3d xi(0.9 * c.mu_static * fn / c.kt_const, 0, 0);
  const Eigen::Vector3d xi0 = xi;
  Eigen::Vector3d ft = laws::tangential_force(c, k, fn, 1e-9, xi, true);
  EXPECT_NEAR(ft.x(), -c.kt_const * xi0.x(), 1e-15);  // same arithmetic, rounding only
  EXPECT_NEAR((xi - xi0).norm(), 0, 1e-20);
  // slide: spring 1.1 mu_s F_n -> |F_t| = mu_d F_n opposite the spring, xi shortened
  xi = Eigen::Vector3d(1.1 * c.mu_static * fn / c.kt_const, 0, 0);
  ft = laws::tangential_force(c, k, fn, 1e-9, xi, true);
  EXPECT_NEAR(ft.x(), -c.mu_dynamic * fn, 1e-18);
  EXPECT_NEAR(std::abs(ft.y()) + std::abs(ft.z()), 0, 1e-20);
  EXPECT_NEAR(xi.x(), c.mu_dynamic * fn / c.kt_const, 1e-15);
}

// a 10 um bead on the medium under gravity (no drag: dry), pushed sideways at v0
struct Slide {
  double v_final, decel;
};
Slide launch(bool rotation, double mu, double t_end) {
  v1::Scene sc;
  sc.set_name("sliding sphere");
  auto* d = sc.mutable_domain();
  d->set_lx_m(1e-3), d->set_ly_m(1e-4), d->set_liquid_height_m(1e-4);
  sc.mutable_fluid()->set_no_drag(true);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(1500), p->set_diameter_m(10e-6);
  auto* q = p->add_explicit_();
  q->set_x_m(1e-5), q->set_y_m(5e-5), q->set_z_m(5e-6), q->set_vx_m_per_s(1e-3);
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::HERTZ_MATERIAL), c->set_youngs_modulus_pa(1e9),
      c->set_poisson_ratio(0.3);
  c->set_restitution(0.5), c->set_friction_static(mu), c->set_friction_dynamic(mu),
      c->set_rotation(rotation);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_stop()->set_end_time_s(1);
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  double v_mid = 0, t_mid = 0.25 * t_end, v_q = 0, t_q = 0.5 * t_end;
  while (s.t < t_end) {
    step(m, s);
    if (v_mid == 0 && s.t >= t_mid) v_mid = s.v[0].x(), t_mid = s.t;
    if (v_q == 0 && s.t >= t_q) v_q = s.v[0].x(), t_q = s.t;
  }
  return {s.v[0].x(), (v_mid - v_q) / (t_q - t_mid)};
}

TEST(ContactTangential, SlidingSphereRollsAtFiveSevenths) {
  const double v0 = 1e-3, g = 9.81 * (1 - 998.0 / 1500);
  for (double mu : {0.2, 0.5}) {
    // sliding lasts t = 2 v0/(7 mu g'); run 2x that
    const Slide r = launch(true, mu, 4 * v0 / (7 * mu * g));
    // classic result v = 5/7 v0 for a solid sphere; the contact spring's elastic
    // stick-slip phase shifts it by ~k_t-period effects, 1e-3 relative
    EXPECT_NEAR(r.v_final, 5.0 / 7.0 * v0, 1e-3 * v0) << "mu = " << mu;
    testing::record_validation(
        "rolling speed of a sliding sphere, mu = " + std::to_string(mu).substr(0, 3),
        "analytic: 5/7 v0 (I = 2/5 m a^2)", 5.0 / 7.0 * v0, r.v_final, 1e-3, true, "m/s");
  }
}

TEST(ContactTangential, SlidingWithoutRotationDeceleratesAtMuG) {
  const double v0 = 1e-3, g = 9.81 * (1 - 998.0 / 1500), mu = 0.3;
  const Slide r = launch(false, mu, 0.8 * v0 / (mu * g));
  // deceleration mu_d F_n/m with F_n = m g' (buoyant weight, eq. 2) in steady contact;
  // the settling bounce at the start is over by t_end/4. 1e-3 relative
  EXPECT_NEAR(r.decel, mu * g, 1e-3 * mu * g);
  testing::record_validation("sliding deceleration without rotation",
                             "analytic: mu_d g (1 - rho_l/rho_s)", mu * g, r.decel, 1e-3, true,
                             "m/s^2");
}

// two equal beads meet off centre, without gravity, walls or drag, while a third flies
// free. friction turns both beads of the pair the same way (the torque -a n x F_t on each,
// docs/physics.md §4.4), and the total angular momentum about the origin, the sum of
// m x cross v + I omega (I = 2/5 m a^2), is kept: the pair force acts along the line of
// centres but for the tangential part, whose moment the spins take up. the centres lie
// d - delta apart, not d, so the balance holds to delta/d of the spins' share. the free
// bead never turns: its torque stays +0 and its spin kicks are skipped.
TEST(ContactTangential, ObliqueCollisionKeepsAngularMomentum) {
  v1::Scene sc;
  sc.set_name("oblique collision");
  auto* d = sc.mutable_domain();
  d->set_lx_m(2e-4), d->set_ly_m(2e-4), d->set_liquid_height_m(2e-4), d->set_gravity_off(true);
  sc.mutable_fluid()->set_no_drag(true);
  auto* p = sc.mutable_particles();
  p->set_density_kg_m3(1500), p->set_diameter_m(10e-6);
  auto add = [&](double x, double y, double z, double vx, double vy) {
    auto* q = p->add_explicit_();
    q->set_x_m(x), q->set_y_m(y), q->set_z_m(z), q->set_vx_m_per_s(vx), q->set_vy_m_per_s(vy);
  };
  add(5e-5, 1e-4, 1e-4, 5e-3, 0);  // the pair, 0.4 d apart across their paths
  add(7e-5, 1.04e-4, 1e-4, -5e-3, 0);
  add(1.5e-4, 5e-5, 1.5e-4, 0, 1e-3);  // free
  auto* c = sc.mutable_contact();
  c->set_stiffness_model(v1::HERTZ_MATERIAL), c->set_youngs_modulus_pa(1e6),
      c->set_poisson_ratio(0.3);
  c->set_restitution(0.5), c->set_friction_static(0.5), c->set_friction_dynamic(0.5),
      c->set_rotation(true);
  sc.mutable_process()->set_mode(v1::NO_FLOW);
  sc.mutable_stop()->set_end_time_s(3e-3);
  const Model m = compile(sc);
  State s = make_state(m);
  initialize(m, s);
  auto momentum = [&](bool spins) {
    Vec3 l = Vec3::Zero();
    for (int id = 0; id < m.n; ++id) {
      const int i = s.index_of[id];
      l += m.mass[id] * s.x[i].cross(s.v[i]);
      if (spins) l += s.omega[i] / m.inv_inertia[id];
    }
    return l;
  };
  const Vec3 l0 = momentum(true);
  double delta = 0;  // the largest overlap [m]
  while (s.t < 3e-3) {
    step(m, s);
    delta = std::max(delta, s.max_overlap_rel * m.d_mean);
  }
  const Vec3 wa = s.omega[s.index_of[0]], wb = s.omega[s.index_of[1]];
  const Vec3 l = momentum(true);
  const double change = (l - l0).norm(), spins = (l - momentum(false)).norm();
  ASSERT_GT(wa.norm(), 0) << "the pair did not turn";
  EXPECT_NEAR((wa - wb).norm(), 0, 1e-12 * wa.norm());
  EXPECT_LT(change, delta / m.d_mean * spins);
  EXPECT_EQ(s.omega[s.index_of[2]], Vec3::Zero());
  EXPECT_EQ(s.v[s.index_of[2]], Vec3(0, 1e-3, 0));
  testing::record_validation("angular momentum of an oblique frictional collision",
                             "conservation: |L_end - L_0| / |L_spins|", 0.0, change / spins,
                             delta / m.d_mean, false, "-");
}

}  // namespace
}  // namespace magfilt
