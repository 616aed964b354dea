// far_interval.cc: the split in time of the dipole term (far_interval.h; docs/physics.md
// §3.7).
#include "core/model/far_interval.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/laws/van_der_waals.h"
#include "core/model/time_scales.h"
#include "core/terms/dipole.h"
#include "core/terms/lists.h"

namespace magfilt {

namespace {

constexpr double kZeta3 = 1.2020569031595942;  // sum 1/n^3: energy of a chain end
constexpr double kZeta4 = 1.0823232337111382;  // sum 1/n^4: force of a chain end

// cost weights per list entry, relative to one near-list entry per step (measured on
// scenes/paper-fig6-field-sweep at 0.1 T, docs/performance/field-cost.md): a far
// entry per pass (a full list whose pairs are evaluated once each, from the lower id:
// every entry is read, half of them evaluated), and a far entry per list build (the
// cell search over the stencil and the sort of the row)
constexpr double kFarEntryWeight = 0.45;
constexpr double kBuildEntryWeight = 4.0;

std::string fmt(double x) {
  std::ostringstream o;
  o.precision(3);
  o << x;
  return o.str();
}

double max_mass(const Model& m) { return m.rho_s * phys::sphere_volume(m.d_max); }
double min_mass(const Model& m) { return m.rho_s * phys::sphere_volume(m.d_min); }

// the far list's entries per particle relative to the near list's, ~ reach^3
double cube(double x) { return x * x * x; }

}  // namespace

FarPairSpeed far_pair_speed(const Model& m) {
  FarPairSpeed s;
  if (!m.on.drag) {
    s.v = 2 * impact_speed(m);
    s.why = "twice the impact speed (no drag: no terminal speed bounds the beads)";
    return s;
  }
  s.u0 = initial_filtrate_velocity(m);
  const double g = m.gravity.norm() * std::abs(1 - m.rho_l / m.rho_s);
  s.settle = m.rho_s * m.d_max * m.d_max / (18 * m.eta) * g;
  for (const auto& v : m.v0) s.v0 = std::max(s.v0, v.norm());
  // the strongest attraction one bead feels and the energy it can take from it
  const double d = m.d_max;
  double f = 0, u = 0;
  if (m.on.dipole) {
    const double mom = max_mass(m) * m.mag.specific_m_bound;
    f += kZeta4 * laws::head_to_tail_force(mom, mom, d);
    u += kZeta3 * laws::head_to_tail_energy(mom, mom, d);
  }
  if (m.on.van_der_waals) {
    const double a = d / 2;
    f += std::abs(laws::force(m.vdw, a, a, d + m.vdw.h_min));
    u += std::abs(laws::energy(m.vdw, a, a, d + m.vdw.h_min));
  }
  const double v_drag = f / (3 * phys::pi * m.eta * m.d_min);
  const double v_energy = u > 0 ? std::sqrt(2 * u / min_mass(m)) : 0.0;
  s.slip = std::min(v_drag, v_energy);
  s.v = s.u0 + s.settle + 2 * (s.v0 + s.slip);
  if (!(s.v > 0)) s.v = 1e-6;
  s.why = "first filtrate velocity " + fmt(s.u0) + " + settling " + fmt(s.settle) +
          " + 2 x (initial speed " + fmt(s.v0) + " + slip " + fmt(s.slip) +
          " under a chain end's attraction at contact) m/s";
  return s;
}

int far_interval_at(const Model& m, double v_far, double rs) {
  const double change = terms::MagneticDipole::dfdr(m, max_mass(m), rs) * v_far * m.dt;
  const double tol = m.force_tolerance * m.f_ref;
  if (!(change > 0)) return 1000000;
  return static_cast<int>(std::clamp(std::floor(tol / change), 1.0, 1e6));
}

double far_split_cost(const Model& m, double rs, int k, double e) {
  // near: a half list out to rs + skin, every step; far: the full list out to the
  // cut-off + skin + e, read at every pass and built anew when a bead moved (e + skin)/2
  const double near = 0.5 * cube(std::max(rs, m.d_max) + m.skin);
  if (rs >= m.dipole_cutoff) return near;
  const double builds_per_step = m.far_carried_speed * m.dt / (0.5 * (e + m.skin));
  return near + cube(m.dipole_cutoff + m.skin + e) *
                    (kFarEntryWeight / std::max(k, 1) + kBuildEntryWeight * builds_per_step);
}

void derive_far_interval(Model& m, int every, double split_rel, double skin_rel) {
  m.dipole_far_every = 1;
  m.dipole_far_error = 0;
  m.dipole_split = 0;
  m.far_skin_extra = 0;
  m.far_pair_speed = 0;
  m.far_carried_speed = 0;
  m.far_pair_speed_by.clear();
  m.far_split_by.clear();
  m.far_every_by.clear();
  m.far_skin_by.clear();
  m.dipole_pair_k = 0;
  if (!m.on.dipole) return;
  // fixed moments of one size: the pair force's prefactor is the same for every pair
  if (!m.on.mutual_dipole && !m.moment.empty() &&
      std::all_of(m.moment.begin(), m.moment.end(), [&](double x) { return x == m.moment[0]; }))
    m.dipole_pair_k = laws::kDipoleForceConst * m.moment[0] * m.moment[0];
  const FarPairSpeed sp = far_pair_speed(m);
  m.far_pair_speed = sp.v;
  m.far_pair_speed_by = sp.why;
  // a far-list rebuild is set off by the fastest bead: carried with the suspension, plus
  // its own speed and its slip towards a chain (a single bead's share of the pair bound)
  m.far_carried_speed = std::max(sp.u0 + sp.settle + sp.v0 + sp.slip, 1e-3 * sp.v);
  const double rc = m.dipole_cutoff;
  // the far list's extra skin e: the list is checked at every near rebuild and built anew
  // when a bead moved (e + skin)/2 since its build; the fastest bead moves at u_0 +
  // v_settle + v_0 + v_slip. e minimises the far passes' reading of the wider list plus the
  // builds (far_split_cost); skin_rel > 0: the user's
  auto best_skin = [&](int k) {
    double best_e = 0, best = INFINITY;
    for (int q = 0; q <= 40; ++q) {
      const double e = m.d_mean * q / 20.0;  // 0 to 2 d
      const double c = far_split_cost(m, m.d_max, k, e);
      if (c < best) best = c, best_e = e;
    }
    return best_e;
  };
  // candidate splits from contact of the largest pair to the cut-off
  auto split_at = [&](int q) { return m.d_max + (rc - m.d_max) * q / 80.0; };
  double rs = rc;
  int k = 1;
  if (split_rel > 0) {
    rs = std::min(split_rel * m.d_mean, rc);
    k = every > 0 ? every : far_interval_at(m, sp.v, rs);
    m.far_split_by = "numerics.dipole_split_rel";
    m.far_every_by = every > 0 ? "numerics.dipole_far_every"
                               : "the bound at the split (held change <= force tolerance)";
  } else if (every > 0) {
    // the smallest split at which the bound holds for the user's k
    k = every;
    rs = rc;
    for (int q = 0; q < 80; ++q)
      if (far_interval_at(m, sp.v, split_at(q)) >= every) {
        rs = split_at(q);
        break;
      }
    m.far_every_by = "numerics.dipole_far_every";
    m.far_split_by = rs >= rc ? "the bound: no split below the cut-off holds it for this k"
                              : "the bound: the smallest distance where k passes hold it";
  } else {
    // the split that minimises the estimated work per step, k from the bound there
    double best = far_split_cost(m, rc, 1, 0);
    for (int q = 0; q < 80; ++q) {
      const double r = split_at(q);
      const int kq = far_interval_at(m, sp.v, r);
      if (kq <= 1) continue;
      const double c = far_split_cost(m, r, kq, best_skin(kq));
      if (c < best) best = c, rs = r, k = kq;
    }
    m.far_split_by = rs >= rc ? "the estimated work: every pair in the near list is cheapest"
                              : "the estimated work per step (near entries every step, far "
                                "entries every k steps)";
    m.far_every_by = "the bound at the split (held change <= force tolerance)";
  }
  if (rs >= rc || k <= 1) {
    // no held part: every pair within the cut-off in the near list, every step
    m.dipole_split = rc;
    m.dipole_far_every = 1;
    if (every == 1) m.far_every_by = "numerics.dipole_far_every";
    update_near_gap(m);
    return;
  }
  m.dipole_split = rs;
  m.dipole_far_every = k;
  m.dipole_far_error = terms::MagneticDipole::dfdr(m, max_mass(m), rs) * sp.v * k * m.dt / m.f_ref;
  if (skin_rel > 0) {
    m.far_skin_extra = skin_rel * m.d_mean;
    m.far_skin_by = "numerics.far_list_skin_rel";
  } else {
    m.far_skin_extra = best_skin(k);
    m.far_skin_by = "the estimated far passes plus list builds, beads at up to " +
                    fmt(m.far_carried_speed) + " m/s (carried + slip)";
  }
  update_near_gap(m);
}

}  // namespace magfilt
