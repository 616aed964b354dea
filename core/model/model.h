// model.h: the compiled, immutable model of a scene (MuJoCo-style: spec -> model).
// every stage is f(const Model&, State&); the model holds only what the scene uses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/laws/double_layer.h"
#include "core/laws/magnetization.h"
#include "core/laws/van_der_waals.h"

namespace magfilt {

using Vec3 = Eigen::Vector3d;

enum class IntegratorKind { kVelocityVerlet, kAbm3, kBeeman, kEuler };
enum class FlowKind { kNone, kConstantPressure, kConstantRate };

// feature flags: a stage skips what the scene does not use.
struct Flags {
  bool gravity = false;            // paper eq. 2
  bool drag = false;               // paper eq. 3
  bool magnetic_external = false;  // paper eq. 4 (field gradient)
  bool double_layer = false;       // paper eq. 5 (docs/physics.md §3.1: sign corrected)
  bool van_der_waals =
      false;            // paper eq. 6 (docs/physics.md §3.2-3.3: exact Hamaker + Born minimum)
  bool dipole = false;  // paper eq. 7
  bool mutual_dipole = false;  // moments include neighbour fields (docs/physics.md §3.5)
  bool tangential = false;     // paper eq. 12-16
  bool rotation = false;       // paper outlook; I = 0.1 m d^2
  bool flow = false;           // 1-D liquid flow (paper 2.1, docs/physics.md §6.1)
};

// soft-sphere contact (paper eq. 9-16, docs/physics.md §4).
struct ContactModel {
  bool hertz_material = false;  // k_n from E*, R* per pair; else constant k_n (eq. 10)
  double e_star = 0;            // effective modulus E* [Pa]
  double g_star = 0;            // effective shear modulus G* [Pa]
  double kn_const = 0;          // eq. 10: F_max / lambda_0^1.5 [N/m^1.5]
  double kt_const = 0;          // eq. 12: mu_s F_max / lambda_0 [N/m]
  double f_max = 0;             // [N]
  double lambda0 = 0;           // [m]
  double restitution = 1;
  double damping_beta = 0;  // ln(e)/sqrt(ln(e)^2 + pi^2) (docs/physics.md §4.3, Tsuji model)
  // Hertz-Mindlin dashpot factors (laws/contact.h derive_contact_factors, docs/physics.md
  // §4.7): eta = factor * sqrt(m* sqrt(R* lambda)) [kg^1/2 m^-1/2 s^-1]
  double hertz_eta_n = 0;
  double hertz_eta_t = 0;
  double mu_static = 0;
  double mu_dynamic = 0;
  double max_overlap_rel = 0.05;
};

struct MagneticModel {
  double b = 0;                // applied |B| [T]
  Vec3 dir = Vec3(0, 0, 1);    // field direction
  double grad_b = 0;           // d|B|/dz [T/m]
  laws::MagnetizationLaw law;  // M(H) (docs/physics.md §3.5)
  double h0 = 0;               // applied field strength H = B/mu_0 [A/m]
  double specific_m = 0;       // M(H_0) [A m^2/kg]
  // the largest M any bead can carry [A m^2/kg]: M(H_0) with fixed moments; with mutual
  // moments the a-priori chain bound (laws/magnetization.h mutual_moment_bound). the
  // dipole cut-off, its error and the dipole time scales use it.
  double specific_m_bound = 0;
  double mutual_tol = 1e-6;
  int mutual_max_iter = 50;
};

struct FlowModel {
  FlowKind kind = FlowKind::kNone;
  double dp = 0;       // [Pa]
  double r_m = 0;      // filter medium resistance [1/m]
  double u_const = 0;  // constant-rate superficial velocity [m/s]
  double k0 = 2.5;
  double tortuosity = 1.4142135623730951;
  bool measured_tortuosity = false;
  // the final result's geodesic tortuosity: always with flow, on request without
  bool final_tortuosity = true;
};

// what set a long-range cut-off (docs/physics.md §3.6): the criterion with the smallest
// force threshold, i.e. the longest reach; kContact when the force at contact is already
// below every threshold.
enum class CutoffCriterion { kContact, kForceTolerance, kDrift, kBrownian };

// the force thresholds of the cut-off criteria [N]; a pair force above any of them is kept,
// so the cut-off lies where the largest pair's force falls to the smallest (`keep`).
struct CutoffThresholds {
  double tolerance = 0;  // numerics.force_tolerance x f_ref
  double drift = 0;      // moves a pair cutoff_drift_rel x d_min over the run; 0 = off
  double brownian = 0;   // k_B T / d_max, in a fluid only; 0 = off
  double keep = 0;       // the smallest active threshold
  CutoffCriterion by = CutoffCriterion::kForceTolerance;
  bool ballistic = false;  // the drift is ballistic (no drag)
};

// one entry of the registry of active terms, as the scene compiled it.
struct TermUse {
  std::string name;
  std::string source;
  double cutoff = 0;           // centre distance [m], 0 = none
  double cutoff_error = 0;     // relative force error at the cut-off
  std::string cutoff_by;       // the criterion that set the cut-off ("" = no cut-off)
  bool cutoff_capped = false;  // clamped below the criterion's reach (list size)
  int every = 1;               // update interval [steps]
};

struct Model {
  // domain: periodic in x, y; filter medium at z = 0.
  double lx = 0, ly = 0;
  double liquid_height0 = 0;
  Vec3 gravity = Vec3::Zero();

  // fluid
  double eta = 1e-3, rho_l = 998, temperature = 293.15, eps_r = 78.5;

  // particles: per-particle constant tables (hot, read every step).
  int n = 0;
  std::vector<double> radius, mass, inv_mass, inv_inertia, drag_coef;  // drag_coef = 3 pi eta d
  std::vector<double> moment;  // |m| [A m^2] in the FIXED model
  double rho_s = 0;
  double d_mean = 0, d_min = 0, d_max = 0;

  // initial state (explicit, or placed at compile time from the seed)
  std::vector<Vec3> x0, v0;
  uint64_t seed = 0;

  Flags on;
  ContactModel contact;
  laws::DoubleLayerParams dl;
  laws::VdwParams vdw;
  MagneticModel mag;
  FlowModel flow;

  // neighbour lists: near (contact + DLVO) and far (dipole), both with the same skin.
  double skin = 0;
  // list reach of a pair = a_i + a_j + gap + skin
  double near_gap = 0;     // surface gap the near list covers [m]: the largest of the near
                           // terms' cutoff_gap() (terms/lists.h); 0 = contact only
  double colloid_gap = 0;  // surface gap of the DLVO cut-off [m] (the DLVO terms act within it)
  bool colloid_gap_capped = false;  // capped below the criteria's gap (time_scales.h)
  // the cut-off criteria (docs/physics.md §3.6) and which one set each long-range cut-off
  double cutoff_drift_rel = 0.01;  // allowed drift over the run / d_min
  bool cutoff_tolerance_only = false;
  CutoffThresholds cut;
  CutoffCriterion colloid_cutoff_by = CutoffCriterion::kContact;
  CutoffCriterion dipole_cutoff_by = CutoffCriterion::kContact;
  double far_gap = 0;                 // surface gap of the dipole cut-off [m]
  double dipole_cutoff = 0;           // centre distance of the dipole cut-off [m]
  bool dipole_cutoff_capped = false;  // capped below the criteria's distance (time_scales.h)
  // multiple time stepping of the dipole (paper 3.2: separate update intervals): pairs
  // closer than dipole_split ride in the near list every step; the far part, dipole_split
  // <= r < dipole_cutoff, is evaluated every dipole_far_every steps and held in between
  // (far_interval.cc derive_far_interval). dipole_far_error: the bound on the change of a
  // held pair force over one interval, relative to f_ref.
  double dipole_split = 0;  // centre distance [m]; 0 = no near part (every pair far)
  int dipole_far_every = 1;
  double dipole_far_error = 0;
  // extra skin of the far list [m]: it is checked at every near rebuild and rebuilt only
  // when a particle moved more than far_skin_extra/2 since its build (neighbor.cc)
  double far_skin_extra = 0;
  // the bound's relative speed of a far pair and the fastest bead's speed (carried + slip)
  // [m/s] (far_interval.h), and what set the speed, split, interval and far skin (--explain)
  double far_pair_speed = 0, far_carried_speed = 0;
  std::string far_pair_speed_by, far_split_by, far_every_by, far_skin_by;

  // integration
  IntegratorKind integrator = IntegratorKind::kVelocityVerlet;
  // the linear Stokes drag integrated exactly over the step (exponential integrator,
  // velocity Verlet; docs/physics.md §5.4), set only when the model has drag
  bool exact_drag = false;
  double dt = 0;
  std::string dt_limited_by;
  double dt_stable = 0;      // predicted stability limit of the chosen integrator [s]
  double contact_omega = 0;  // omega_0 of the stiffest expected contact [1/s]
  double tau_p = 0;          // particle response time rho_s d^2/(18 eta) [s]
  bool allow_unstable = false;
  int threads = 1;
  bool threads_fixed = false;  // every step on the pool (else core/step/thread_choice.h)
  // the state is re-sorted into the near list's spatial order at list builds
  // (core/step/particle_order.h); the results are the same either way
  bool spatial_storage = false;
  std::string storage_why;  // what chose it (numerics.particle_storage), for --explain

  // intervals [steps] (paper 3.2)
  int every_neighbor = 1, every_moment = 1, every_analysis = 1, every_flow = 1;
  double sample_interval = 0;
  // particle snapshots every this much simulated time [s] from t = 0 (0: the final
  // state only; core/snapshot.h)
  double snapshot_interval = 0;

  // stop
  double end_time = 0;
  bool stop_surface_meets_cake = false;
  double stop_min_rate_fraction = 0;
  int64_t max_steps = 0;

  // reference force for cut-offs and failure checks [N]
  double f_ref = 0;
  double force_tolerance = 1e-3;

  std::vector<TermUse> terms;
};

}  // namespace magfilt
