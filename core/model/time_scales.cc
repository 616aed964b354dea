#include "core/model/time_scales.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/laws/constants.h"
#include "core/laws/dipole.h"
#include "core/step/integrate.h"
#include "core/terms/lists.h"

namespace magfilt {

double initial_filtrate_velocity(const Model& m) {
  switch (m.flow.kind) {
    case FlowKind::kConstantPressure:
      return m.flow.r_m > 0 ? m.flow.dp / (m.eta * m.flow.r_m) : 0;
    case FlowKind::kConstantRate:
      return m.flow.u_const;
    case FlowKind::kNone:
      return 0;
  }
  return 0;
}

namespace {
double mean_mass(const Model& m) { return m.rho_s * phys::sphere_volume(m.d_mean); }
double buoyant_weight(const Model& m) {
  return mean_mass(m) * std::abs(1 - m.rho_l / m.rho_s) * m.gravity.norm();
}
double max_mass(const Model& m) { return m.rho_s * phys::sphere_volume(m.d_max); }

// the largest pair (d_max) in contact: attractive force and energy of the dipoles
// (head-to-tail, docs/physics.md §3.4: 6 mu_0 m^2/(4 pi d^4), U = -2 mu_0 m^2/(4 pi d^3)) and of
// van der waals at the born minimum; the double layer's energy there (repulsive). [N], [J]
struct ContactPair {
  double f_attr = 0, u_attr = 0, f_rep = 0, u_rep = 0;
};
ContactPair contact_pair(const Model& m) {
  ContactPair c;
  const double a = m.d_max / 2, d = m.d_max;
  if (m.on.dipole) {
    const double mom = max_mass(m) * m.mag.specific_m_bound;
    c.f_attr += laws::head_to_tail_force(mom, mom, d);
    c.u_attr += laws::head_to_tail_energy(mom, mom, d);
  }
  if (m.on.van_der_waals) {
    c.f_attr += std::abs(laws::force(m.vdw, a, a, d + m.vdw.h_min));
    c.u_attr += std::abs(laws::energy(m.vdw, a, a, d + m.vdw.h_min));
  }
  if (m.on.double_layer) {
    c.f_rep += laws::force(m.dl, a, a, d + m.vdw.h_min);
    c.u_rep += laws::energy(m.dl, a, a, d + m.vdw.h_min);
  }
  return c;
}

// relative speed the pair forces can give two particles: all pair energy released as
// kinetic energy of the reduced mass (an upper bound), and with drag the terminal speed
// 2 F/(3 pi eta d) under the largest pair force (also an upper bound); the smaller.
double pair_driven_speed(const Model& m) {
  const ContactPair c = contact_pair(m);
  const double u = c.u_attr + c.u_rep;
  if (!(u > 0)) return 0;
  const double v_energy = std::sqrt(2 * u / (max_mass(m) / 2));
  if (!m.on.drag) return v_energy;
  const double v_drag = 2 * (c.f_attr + c.f_rep) / (3 * phys::pi * m.eta * m.d_max);
  return std::min(v_energy, v_drag);
}

}  // namespace

double reference_force(const Model& m) {
  const double drag =
      m.on.drag ? 3 * phys::pi * m.eta * m.d_mean * initial_filtrate_velocity(m) : 0;
  double f = std::max(drag, buoyant_weight(m));
  // neither drag nor gravity: the strongest pair force at contact sets the scale
  if (f == 0 && m.mag.specific_m > 0 && m.mag.b > 0) {
    const double mom = mean_mass(m) * m.mag.specific_m;
    f = laws::head_to_tail_force(mom, mom, m.d_mean);
  }
  // ... or the colloidal forces of a mean pair at the born minimum
  const double a = m.d_mean / 2, r_born = m.d_mean + m.vdw.h_min;
  if (f == 0 && m.on.van_der_waals) f = std::abs(laws::force(m.vdw, a, a, r_born));
  if (f == 0 && m.on.double_layer) f = laws::force(m.dl, a, a, r_born);
  return f > 0 ? f : 1e-12;
}

double impact_speed(const Model& m) {
  double v = initial_filtrate_velocity(m);
  const double tau_p = m.rho_s * m.d_mean * m.d_mean / (18 * m.eta);
  const double g = m.gravity.norm() * std::abs(1 - m.rho_l / m.rho_s);
  v = std::max(v, m.on.drag ? tau_p * g : std::sqrt(2 * g * std::max(m.liquid_height0, m.d_mean)));
  for (const auto& v0 : m.v0) v = std::max(v, v0.norm());
  // dipoles and van der waals can drive approaches far faster than drag or weight
  v = std::max(v, pair_driven_speed(m));
  return v > 0 ? v : 1e-6;
}

double estimate_max_contact_force(const Model& m) {
  // particles per column: solid volume over the footprint of one particle
  const double column = std::max(1.0, m.n * (phys::pi * m.d_mean * m.d_mean / 4) / (m.lx * m.ly));
  // plus the pair attraction a contact carries in a chain: dipoles along a chain load
  // each bond with zeta(3) = 1.202 times the pair force (sum of n/n^4), vdw at h_min
  const ContactPair c = contact_pair(m);
  const double mom = max_mass(m) * m.mag.specific_m_bound;
  const double f_dip = m.on.dipole ? laws::head_to_tail_force(mom, mom, m.d_max) : 0;
  return reference_force(m) * column + c.f_attr + 0.202 * f_dip;
}

CutoffThresholds cutoff_thresholds(const Model& m) {
  CutoffThresholds c;
  c.tolerance = m.force_tolerance * m.f_ref;
  c.keep = c.tolerance;
  c.by = CutoffCriterion::kForceTolerance;
  if (m.cutoff_tolerance_only) return c;
  const double t = m.end_time, d = m.d_min;
  if (t > 0) {
    // the pair's relative displacement under a constant F over the run: both beads move
    if (m.on.drag) {
      c.drift = m.cutoff_drift_rel * d * 3 * phys::pi * m.eta * d / (2 * t);
    } else {
      c.ballistic = true;
      c.drift = m.cutoff_drift_rel * d * m.rho_s * phys::sphere_volume(d) / (t * t);
    }
  }
  if (m.on.drag) c.brownian = phys::k_B * m.temperature / m.d_max;
  for (auto [f, by] : {std::pair{c.drift, CutoffCriterion::kDrift},
                       std::pair{c.brownian, CutoffCriterion::kBrownian}})
    if (f > 0 && f < c.keep) {
      c.keep = f;
      c.by = by;
    }
  return c;
}

std::string cutoff_criterion_name(const Model& m, CutoffCriterion c) {
  std::ostringstream o;
  o.precision(3);
  switch (c) {
    case CutoffCriterion::kContact:
      return "contact only: the force at contact is below every criterion";
    case CutoffCriterion::kForceTolerance:
      o << "force tolerance (" << m.force_tolerance << " x the reference force)";
      break;
    case CutoffCriterion::kDrift:
      o << "drift over the run (" << m.cutoff_drift_rel << " d in " << m.end_time << " s, "
        << (m.cut.ballistic ? "ballistic, no drag" : "Stokes drift") << ")";
      break;
    case CutoffCriterion::kBrownian:
      o << "Brownian force scale (k_B T/d at " << m.temperature << " K)";
      break;
  }
  return o.str();
}

void derive_cutoffs(Model& m) {
  // the largest pair (d_max, largest moment) bounds every other pair's force at a given
  // gap or distance, so every neglected pair force is below every criterion's threshold
  m.cut = cutoff_thresholds(m);
  // DLVO: the largest gap of the colloidal terms (terms/lists.h), where the largest pair's
  // force falls to m.cut.keep
  m.colloid_gap = 0;
  m.colloid_gap_capped = false;
  terms::for_each_term<terms::PairTerms>([&]<class T>() {
    if constexpr (requires { T::kColloid; })
      if (T::active(m)) m.colloid_gap = std::max(m.colloid_gap, T::cutoff_gap(m));
  });
  m.colloid_cutoff_by = m.colloid_gap > 0 ? m.cut.by : CutoffCriterion::kContact;
  if (m.colloid_gap > kColloidGapCapDiameters * m.d_max) {
    m.colloid_gap = kColloidGapCapDiameters * m.d_max;
    m.colloid_gap_capped = true;
  }
  m.far_gap = 0;
  m.dipole_cutoff = 0;
  m.dipole_cutoff_capped = false;
  m.dipole_cutoff_by = CutoffCriterion::kContact;
  m.dipole_split = 0;
  if (m.on.dipole) {
    // paper eq. 7 is 1/r^4: the centre distance where the head-to-tail force of the
    // largest moments falls to m.cut.keep, at least contact of the largest pair
    const double r_keep = laws::dipole_cutoff(max_mass(m) * m.mag.specific_m_bound, m.cut.keep, 1);
    double rc = std::max(r_keep, m.d_max);
    if (r_keep > m.d_max) m.dipole_cutoff_by = m.cut.by;
    const double cap = kDipoleCutoffCapDiameters * m.d_mean;
    if (rc > cap) {
      rc = cap;
      m.dipole_cutoff_capped = true;
    }
    m.dipole_cutoff = rc;
    // the far list reaches a_i + a_j + far_gap + skin: cover rc for the smallest pair too
    m.far_gap = std::max(0.0, rc - m.d_min);
  }
  update_near_gap(m);
}

void update_near_gap(Model& m) {
  // the near list covers the largest reach of the active near terms
  m.near_gap = 0;
  terms::for_each_term<terms::PairTerms>([&]<class T>() {
    if (T::active(m)) m.near_gap = std::max(m.near_gap, T::cutoff_gap(m));
  });
}

TimeScales time_scales(const Model& m) {
  TimeScales ts;
  const double m_min = m.rho_s * phys::sphere_volume(m.d_min);
  const double m_eff = m_min / 2;  // two smallest particles: the stiffest pair per mass
  const double r_eff = m.d_min / 4;
  const double v = impact_speed(m);
  const ContactModel& c = m.contact;
  const double kn = c.hertz_material ? (4.0 / 3.0) * c.e_star * std::sqrt(r_eff) : c.kn_const;
  // overlaps: at impact, 1/2 m* v_rel^2 = 2/5 k_n lambda^2.5 with v_rel = 2 v (head-on
  // pair; the wall contact, m* = m, R* = a, v_rel = v, is softer per mass); under F_max
  const double lam_imp = std::pow(5 * m_eff * 4 * v * v / (4 * kn), 0.4);
  const double f_load = c.hertz_material ? estimate_max_contact_force(m) : c.f_max;
  const double lam_load = std::pow(f_load / kn, 2.0 / 3.0);
  ts.lambda_max = std::max(lam_imp, lam_load);
  ts.contact_omega =
      std::sqrt(1.5 * kn * std::sqrt(ts.lambda_max) / m_eff);  // docs/physics.md §5.2
  // the damping ratio of the tsuji damping against the local stiffness S_n = 1.5 k_n
  // sqrt(lambda): eta_n/(2 sqrt(m* S_n)) = sqrt(5/6) |beta| (contact.h), at every overlap
  const double zeta = std::sqrt(5.0 / 6.0) * std::abs(c.damping_beta);
  const double odt = stable_omega_dt_zeta(m.integrator, zeta);
  double dt = odt / ts.contact_omega;
  ts.limited_by = "contact";
  std::ostringstream d;
  d.precision(3);
  d << "omega_0 = " << ts.contact_omega << " 1/s at overlap " << ts.lambda_max
    << " m, omega_0 dt <= " << odt << " at damping ratio " << zeta;
  ts.detail = d.str();
  auto consider = [&](double cand, const char* name, const std::string& why) {
    if (cand > 0 && cand < dt) {
      dt = cand;
      ts.limited_by = name;
      ts.detail = why;
    }
  };
  // drag relaxation v' = -v/tau_p: explicit updates need dt below ~tau_p (docs/physics.md §5.3);
  // the exact drag update relaxes with e^{-dt/tau_p} at any dt (§5.4): no limit
  if (m.on.drag) {
    ts.tau_p = m.rho_s * m.d_min * m.d_min / (18 * m.eta);
    ts.dt_drag = stable_relaxation_dt(m.integrator) * ts.tau_p;
    ts.drag_exact = m.exact_drag;
    std::ostringstream w;
    w.precision(3);
    w << "tau_p = " << ts.tau_p << " s, dt/tau_p <= " << stable_relaxation_dt(m.integrator);
    if (!m.exact_drag) consider(ts.dt_drag, "drag", w.str());
  }
  // colloidal forces (docs/physics.md §3.1-3.3), analytic dF/dh of the smallest equal pair. only a
  // restoring stiffness k = -dF/dh > 0 (double layer, a DLVO secondary minimum) makes an
  // oscillation that an explicit scheme can make unstable: omega = sqrt(k/m*). the van
  // der waals attraction has dF/dh > 0 (anti-restoring, ~ H a_eff/(3 h^3) at h_min): it
  // grows exponentially, not oscillates, and the born minimum caps it at F(h_min) for
  // h < h_min, so a coarse step only misplaces the bounded work F(h_min) v dt of the last
  // nanometres; its stiffness is reported (vdw_omega), and its load and the approach
  // speed it drives enter the contact scale above (estimate_max_contact_force,
  // impact_speed). both terms are evaluated at max(h, h_min) (terms/double_layer.h,
  // terms/van_der_waals.h).
  if (m.on.van_der_waals || m.on.double_layer) {
    const double a = m.d_min / 2, hmin = m.vdw.h_min > 0 ? m.vdw.h_min : 0.4e-9;
    // dF/dh of the active colloidal terms (terms/lists.h)
    auto dfdh = [&](double h) {
      double k = 0;
      terms::for_each_term<terms::PairTerms>([&]<class T>() {
        if constexpr (requires { T::kColloid; })
          if (T::active(m)) k += T::dfdr(m, a, 2 * a + h);
      });
      return k;
    };
    // restoring stiffness: largest -dF/dh on a log grid from h_min to beyond the cut-off
    const double hmax =
        std::max({20 * hmin, 2 * m.colloid_gap, m.on.double_layer ? 20 / m.dl.kappa : 0.0});
    double k_rest = 0, h_at = hmin;
    for (int q = 0; q <= 400; ++q) {
      const double h = hmin * std::pow(hmax / hmin, q / 400.0);
      if (-dfdh(h) > k_rest) {
        k_rest = -dfdh(h);
        h_at = h;
      }
    }
    if (m.on.van_der_waals)
      ts.vdw_omega = std::sqrt(std::abs(terms::VanDerWaals::dfdr(m, a, 2 * a + hmin)) / m_eff);
    ts.colloid_omega = std::sqrt(k_rest / m_eff);
    std::ostringstream w;
    w.precision(3);
    w << "restoring DLVO stiffness -dF/dh = " << k_rest << " N/m at h = " << h_at
      << " m, omega = " << ts.colloid_omega << " 1/s";
    if (k_rest > 0)
      consider(stable_omega_dt(m.integrator, 1.0) / ts.colloid_omega,
               "colloidal forces near contact", w.str());
  }
  // dipoles: stiffness dF/dr = 4 F/r of the head-to-tail force at contact
  if (m.on.dipole) {
    const double k = terms::MagneticDipole::dfdr(m, m_min, m.d_min);
    ts.dipole_omega = std::sqrt(k / m_eff);
    std::ostringstream w;
    w.precision(3);
    w << "dipole stiffness 4F/d = " << k << " N/m";
    consider(stable_omega_dt(m.integrator, 1.0) / ts.dipole_omega, "magnetic dipoles", w.str());
  }
  ts.dt_stable = dt;
  return ts;
}

void derive_intervals(Model& m, int neighbor, int moment, int analysis, int flow) {
  // steps in which a particle at the impact speed moves `frac` diameters
  const double per_step = impact_speed(m) * m.dt;
  auto steps_for = [&](double frac) {
    const double s = frac * m.d_mean / per_step;
    return s > 1 ? static_cast<int>(std::min(s, 1e6)) : 1;  // NaN (0 / 0) gives 1
  };
  m.every_neighbor = neighbor > 0 ? neighbor : 1;  // the skin check is as cheap as a drift
  m.every_moment = moment > 0 ? moment : steps_for(0.01);
  m.every_analysis = analysis > 0 ? analysis : steps_for(0.05);
  m.every_flow = flow > 0 ? flow : steps_for(0.02);
}

}  // namespace magfilt
