// contact.h: soft-sphere contact law (paper section 3.1, eq. 9-16; docs/physics.md §4).
// a pure evaluator: it reads the pair's geometry and relative motion and the contact
// model, and returns the force on particle i; it updates only the pair's own tangential
// displacement (per-contact history, eq. 15) when asked to commit.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "core/laws/constants.h"
#include "core/model/model.h"

namespace magfilt::laws {

// geometry and motion of one contact, seen from particle i.
struct ContactKinematics {
  double overlap;         // lambda = a_i + a_j - r > 0 [m]
  Eigen::Vector3d n;      // unit normal from j to i
  Eigen::Vector3d v_rel;  // velocity of i's contact point relative to j's [m/s]
  double m_eff;           // reduced mass m* [kg]
  double r_eff;           // reduced radius R* [m]
};

// damping parameter of the restitution coefficient e (docs/physics.md §4.3):
// beta = ln e / sqrt(ln^2 e + pi^2), in (-1, 0] for e in (0, 1].
inline double damping_beta(double e) {
  const double le = std::log(e);
  return le / std::sqrt(le * le + phys::pi * phys::pi);
}

// normal stiffness: Hertz from material (docs/physics.md §4.2: 4/3 E* sqrt(R*)) or paper eq. 10.
inline double normal_stiffness(const ContactModel& c, double r_eff) {
  return c.hertz_material ? (4.0 / 3.0) * c.e_star * std::sqrt(r_eff) : c.kn_const;
}

// normal force magnitude (paper eq. 9 with the damping of docs/physics.md §4.3): positive pushes i
// away. eta_n = -2 sqrt(5/6) beta sqrt(m* S_n), S_n = dF/dlambda = 1.5 k_n sqrt(lambda) (Antypov &
// Elliott 2011: gives the restitution e exactly for this model). not clamped at F_n >= 0: near the
// end of the rebound the damping term outweighs the spring and the force turns slightly attractive
// until the overlap closes. the e mapping above holds for exactly this unclamped law (rebound e =
// 0.5000, 0.2000 for e = 0.5, 0.2 by RK4 of the scalar ODE; clamping F_n >= 0 gives 0.550 and 0.325
// instead, and shortens the contact), so the clamp is left out (contact_collision_test.cc). the
// same law holds against the walls with m* = m_i, R* = a_i: e is independent of m*, R*, k_n and the
// impact speed for this damping, so the wall restitution is e too. always_inline (also
// tangential_force): called once per contact in the pair loop, where gcc otherwise kept
// tangential_force out of line (profile: 18 % of a settling run in the call alone); inlining
// changes no arithmetic (-ffp-contract=off), so results are identical.
[[gnu::always_inline]] inline double normal_force(const ContactModel& c, const ContactKinematics& k,
                                                  double* kn_out = nullptr) {
  const double kn = normal_stiffness(c, k.r_eff);
  const double sq = std::sqrt(k.overlap);
  const double s_n = 1.5 * kn * sq;
  const double eta_n = -2.0 * std::sqrt(5.0 / 6.0) * c.damping_beta * std::sqrt(k.m_eff * s_n);
  const double vn = k.v_rel.dot(k.n);  // < 0 while approaching
  if (kn_out) *kn_out = kn;
  return kn * k.overlap * sq - eta_n * vn;
}

// tangential stiffness: paper eq. 12 (mu_s F_max / lambda_0) or Mindlin 8 G* sqrt(R* lambda).
inline double tangential_stiffness(const ContactModel& c, const ContactKinematics& k) {
  return c.hertz_material ? 8.0 * c.g_star * std::sqrt(k.r_eff * k.overlap) : c.kt_const;
}

// tangential force on i (paper eq. 12-16; eq. 13 with the units fix of docs/physics.md §4.4,
// eta_t = 2 sqrt(2/7 m* k_t)). xi is the pair's accumulated tangential displacement;
// stick: F_t = -k_t xi - eta_t v_t while |F_t| <= mu_s |F_n| (eq. 14-15);
// slide: F_t = -mu_d |F_n| t_hat (eq. 16), xi reset to the spring length that carries it.
// with commit == false the history is read but not changed (predictor evaluations).
[[gnu::always_inline]] inline Eigen::Vector3d tangential_force(const ContactModel& c,
                                                               const ContactKinematics& k,
                                                               double fn, double dt,
                                                               Eigen::Vector3d& xi, bool commit) {
  const Eigen::Vector3d vt = k.v_rel - k.v_rel.dot(k.n) * k.n;
  // keep the spring in the current tangent plane (rotate with the contact), then extend
  Eigen::Vector3d x = xi - xi.dot(k.n) * k.n;
  const double len0 = xi.norm(), len1 = x.norm();
  if (len1 > 0) x *= len0 / len1;
  x += vt * dt;
  const double kt = tangential_stiffness(c, k);
  const double eta_t = 2.0 * std::sqrt((2.0 / 7.0) * k.m_eff * kt);
  Eigen::Vector3d ft = -kt * x - eta_t * vt;
  const double fn_abs = std::abs(fn);
  const double ft_abs = ft.norm();
  if (ft_abs > c.mu_static * fn_abs && ft_abs > 0) {
    // slide: dynamic friction along the trial force direction
    ft *= c.mu_dynamic * fn_abs / ft_abs;
    x = (kt > 0) ? Eigen::Vector3d(-(ft + eta_t * vt) / kt) : Eigen::Vector3d::Zero();
  }
  if (commit) xi = x;
  return ft;
}

}  // namespace magfilt::laws
