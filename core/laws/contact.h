// contact.h: soft-sphere contact law (paper section 3.1, eq. 9-16; docs/physics.md §4).
// pure evaluators: they read the pair's geometry and relative motion and the contact
// model, and return the force on particle i; the tangential spring (per-contact history,
// eq. 15) is returned, and stored by the caller only when it commits.
//
// written on plain scalars so that the batched pair loop (terms/contact_batch.h) runs them
// vectorized; the walls and the tests call the Eigen forms at the end. the Hertz-Mindlin
// coefficients share their roots (docs/physics.md §4.7): sqrt(R* lambda) gives the spring
// force and k_t, one more root sqrt(m* sqrt(R* lambda)) both dashpots.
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

// the model's constant factors of the Hertz-Mindlin dashpots (docs/physics.md §4.7), set
// once when the model is compiled: eta_n = hertz_eta_n sqrt(m* sqrt(R* lambda)) with
// hertz_eta_n = -2 sqrt(5/6) beta sqrt(2 E*); eta_t = hertz_eta_t sqrt(m* sqrt(R* lambda))
// with hertz_eta_t = 2 sqrt(16/7 G*).
inline void derive_contact_factors(ContactModel& c) {
  c.hertz_eta_n = -2.0 * std::sqrt(5.0 / 6.0) * c.damping_beta * std::sqrt(2.0 * c.e_star);
  c.hertz_eta_t = 2.0 * std::sqrt((16.0 / 7.0) * c.g_star);
}

// normal stiffness: Hertz from material (docs/physics.md §4.2: 4/3 E* sqrt(R*)) or paper eq. 10.
inline double normal_stiffness(const ContactModel& c, double r_eff) {
  return c.hertz_material ? (4.0 / 3.0) * c.e_star * std::sqrt(r_eff) : c.kn_const;
}

// the coefficients of one contact (docs/physics.md §4.2-4.4, §4.7).
struct ContactCoeffs {
  double f_spring;  // elastic normal force k_n lambda^1.5 [N]
  double eta_n;  // normal dashpot -2 sqrt(5/6) beta sqrt(m* S_n), S_n = 1.5 k_n lambda^0.5 [kg/s]
  double k_t;    // tangential stiffness [N/m]
  double eta_t;  // tangential dashpot 2 sqrt(2/7 m* k_t) [kg/s]
};

// Hertz-Mindlin (k_n = 4/3 E* sqrt(R*), k_t = 8 G* sqrt(R* lambda)) from the two shared
// roots; paper eq. 10/12 (constant k_n, k_t) otherwise.
// kHertz: c.hertz_material, fixed for a loop (the batched loop has no branch inside).
template <bool kHertz>
[[gnu::always_inline]] inline ContactCoeffs contact_coeffs(const ContactModel& c, double overlap,
                                                           double m_eff, double r_eff) {
  ContactCoeffs o;
  if constexpr (kHertz) {
    const double s = std::sqrt(r_eff * overlap);  // sqrt(R* lambda) [m]
    const double q = std::sqrt(m_eff * s);
    o.f_spring = (4.0 / 3.0) * c.e_star * s * overlap;
    o.eta_n = c.hertz_eta_n * q;
    o.k_t = 8.0 * c.g_star * s;
    o.eta_t = c.hertz_eta_t * q;
  } else {
    const double sq = std::sqrt(overlap);
    o.f_spring = c.kn_const * overlap * sq;
    o.eta_n =
        -2.0 * std::sqrt(5.0 / 6.0) * c.damping_beta * std::sqrt(m_eff * 1.5 * c.kn_const * sq);
    o.k_t = c.kt_const;
    o.eta_t = 2.0 * std::sqrt((2.0 / 7.0) * m_eff * c.kt_const);
  }
  return o;
}
[[gnu::always_inline]] inline ContactCoeffs contact_coeffs(const ContactModel& c, double overlap,
                                                           double m_eff, double r_eff) {
  return c.hertz_material ? contact_coeffs<true>(c, overlap, m_eff, r_eff)
                          : contact_coeffs<false>(c, overlap, m_eff, r_eff);
}

// normal force magnitude (paper eq. 9 with the damping of docs/physics.md §4.3): positive pushes i
// away; vn = v_rel . n (< 0 while approaching). eta_n = -2 sqrt(5/6) beta sqrt(m* S_n), S_n =
// dF/dlambda = 1.5 k_n sqrt(lambda) (Antypov & Elliott 2011: gives the restitution e exactly for
// this model). not clamped at F_n >= 0: near the end of the rebound the damping term outweighs the
// spring and the force turns slightly attractive until the overlap closes. the e mapping above
// holds for exactly this unclamped law (rebound e = 0.5000, 0.2000 for e = 0.5, 0.2 by RK4 of the
// scalar ODE; clamping F_n >= 0 gives 0.550 and 0.325 instead, and shortens the contact), so the
// clamp is left out (contact_collision_test.cc). the same law holds against the walls with m* =
// m_i, R* = a_i: e is independent of m*, R*, k_n and the impact speed for this damping, so the
// wall restitution is e too.
[[gnu::always_inline]] inline double normal_force(const ContactCoeffs& q, double vn) {
  return q.f_spring - q.eta_n * vn;
}

// the tangential spring's sticking update and trial force (paper eq. 12-15; eq. 13 with the
// units fix of docs/physics.md §4.4, eta_t = 2 sqrt(2/7 m* k_t)). xi: the pair's spring before
// the step; it is kept in the current tangent plane (rotated with the contact, its length
// kept), then extended by v_t dt. F_t = -k_t xi - eta_t v_t.
struct TangentialTrial {
  double vtx, vty, vtz;  // tangential relative velocity [m/s]
  double xx, xy, xz;     // the spring after the step [m]
  double fx, fy, fz;     // trial force on i [N]
  double f_sq;           // |F_t|^2 [N^2]
};
[[gnu::always_inline]] inline TangentialTrial tangential_trial(const ContactCoeffs& q, double nx,
                                                               double ny, double nz, double vx,
                                                               double vy, double vz, double vn,
                                                               double xix, double xiy, double xiz,
                                                               double dt) {
  TangentialTrial o;
  o.vtx = vx - vn * nx, o.vty = vy - vn * ny, o.vtz = vz - vn * nz;
  const double xn = xix * nx + xiy * ny + xiz * nz;
  double x = xix - xn * nx, y = xiy - xn * ny, z = xiz - xn * nz;
  const double len0_sq = xix * xix + xiy * xiy + xiz * xiz;
  const double len1_sq = x * x + y * y + z * z;
  // len1 = 0: no spring, or one along n (nothing to keep)
  const double root = std::sqrt(len0_sq / (len1_sq > 0 ? len1_sq : 1.0));
  const double keep = len1_sq > 0 ? root : 1.0;
  o.xx = x * keep + o.vtx * dt, o.xy = y * keep + o.vty * dt, o.xz = z * keep + o.vtz * dt;
  o.fx = -q.k_t * o.xx - q.eta_t * o.vtx;
  o.fy = -q.k_t * o.xy - q.eta_t * o.vty;
  o.fz = -q.k_t * o.xz - q.eta_t * o.vtz;
  o.f_sq = o.fx * o.fx + o.fy * o.fy + o.fz * o.fz;
  return o;
}

// Coulomb's limit (eq. 14): the contact slides when |F_t| > mu_s |F_n|.
[[gnu::always_inline]] inline bool slides(const ContactModel& c, double fn, double f_sq) {
  const double limit = c.mu_static * std::abs(fn);
  return f_sq > limit * limit && f_sq > 0;
}

// slide (eq. 16): dynamic friction along the trial force, F_t = -mu_d |F_n| t_hat; the spring
// reset to the length that carries it.
[[gnu::always_inline]] inline void slide(const ContactModel& c, const ContactCoeffs& q, double fn,
                                         TangentialTrial& t) {
  const double scale = c.mu_dynamic * std::abs(fn) / std::sqrt(t.f_sq);
  t.fx *= scale, t.fy *= scale, t.fz *= scale;
  if (q.k_t > 0) {
    t.xx = -(t.fx + q.eta_t * t.vtx) / q.k_t;
    t.xy = -(t.fy + q.eta_t * t.vty) / q.k_t;
    t.xz = -(t.fz + q.eta_t * t.vtz) / q.k_t;
  } else {
    t.xx = t.xy = t.xz = 0;
  }
}

// Eigen forms (walls, tests). normal force magnitude of one contact.
[[gnu::always_inline]] inline double normal_force(const ContactModel& c,
                                                  const ContactKinematics& k) {
  return normal_force(contact_coeffs(c, k.overlap, k.m_eff, k.r_eff), k.v_rel.dot(k.n));
}

// tangential force on i (eq. 12-16): stick while |F_t| <= mu_s |F_n|, else slide. with commit ==
// false the spring xi is read but not changed (predictor evaluations).
[[gnu::always_inline]] inline Eigen::Vector3d tangential_force(const ContactModel& c,
                                                               const ContactKinematics& k,
                                                               const ContactCoeffs& q, double vn,
                                                               double fn, double dt,
                                                               Eigen::Vector3d& xi, bool commit) {
  TangentialTrial t = tangential_trial(q, k.n.x(), k.n.y(), k.n.z(), k.v_rel.x(), k.v_rel.y(),
                                       k.v_rel.z(), vn, xi.x(), xi.y(), xi.z(), dt);
  if (slides(c, fn, t.f_sq)) slide(c, q, fn, t);
  if (commit) xi = Eigen::Vector3d(t.xx, t.xy, t.xz);
  return Eigen::Vector3d(t.fx, t.fy, t.fz);
}
[[gnu::always_inline]] inline Eigen::Vector3d tangential_force(const ContactModel& c,
                                                               const ContactKinematics& k,
                                                               double fn, double dt,
                                                               Eigen::Vector3d& xi, bool commit) {
  return tangential_force(c, k, contact_coeffs(c, k.overlap, k.m_eff, k.r_eff), k.v_rel.dot(k.n),
                          fn, dt, xi, commit);
}

// one contact's normal force magnitude and tangential force, the coefficients computed
// once (walls); xi null: no friction.
struct ContactForce {
  double fn;           // normal force magnitude (positive pushes i away) [N]
  Eigen::Vector3d ft;  // tangential force on i [N]
};
[[gnu::always_inline]] inline ContactForce contact_force(const ContactModel& c,
                                                         const ContactKinematics& k, double dt,
                                                         Eigen::Vector3d* xi, bool commit) {
  const ContactCoeffs q = contact_coeffs(c, k.overlap, k.m_eff, k.r_eff);
  const double vn = k.v_rel.dot(k.n);
  ContactForce o{normal_force(q, vn), Eigen::Vector3d::Zero()};
  if (xi) o.ft = tangential_force(c, k, q, vn, o.fn, dt, *xi, commit);
  return o;
}

}  // namespace magfilt::laws
