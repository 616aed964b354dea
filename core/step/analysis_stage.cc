// analysis_stage.cc: automatic cake surface detection (paper 4.1), cake height and
// porosity, the porosity profile the drag and the flow see, and the cake resistance
// (docs/physics.md §6.1: R_c = sum of layer dz / K_KC(eps_k, d_k)).
#include <algorithm>
#include <cmath>

#include "core/filtration/cake.h"
#include "core/filtration/flow.h"
#include "core/filtration/porosity.h"
#include "core/filtration/tortuosity.h"
#include "core/model/time_scales.h"
#include "core/step/parallel.h"
#include "core/step/particle_order.h"
#include "core/step/step.h"

namespace magfilt {

namespace {

// speed at which the liquid carries a suspended particle [m/s]: the superficial velocity
// while filtrate flows (the last nonzero one once the surface has met the cake), else
// the settling velocity tau_p g' (sedimentation), else the scene's impact speed.
double carrier_speed(const Model& m, const FlowState& f) {
  if (f.u > 0) return f.u;
  if (f.u_drive > 0) return f.u_drive;
  const double g = m.gravity.norm() * std::abs(1 - m.rho_l / m.rho_s);
  if (m.on.drag && g > 0) return m.rho_s * m.d_mean * m.d_mean / (18 * m.eta) * g;
  return impact_speed(m);
}

// measured tortuosity for kozeny-carman (process.measured_tortuosity): re-measured each
// time the cake has grown by one mean diameter (the voxel grid costs ~1e2 steps).
void update_measured_tortuosity(const Model& m, State& s, std::span<const Vec3> x) {
  FlowState& f = s.flow;
  f.tortuosity_used = m.flow.tortuosity;
  if (!m.flow.measured_tortuosity) return;
  if (f.cake_height >= 3 * m.d_mean && f.cake_height >= f.tortuosity_at_height + m.d_mean) {
    const filtration::TortuosityInput in{x, m.radius, s.in_cake, m.lx, m.ly, 0.0, f.cake_height};
    const auto t = filtration::tortuosity(in, {}, f.tortuosity_scratch);
    f.tortuosity_at_height = f.cake_height;
    if (t.ok()) f.tortuosity_geometric = t.tau;
  }
  if (f.tortuosity_geometric > 0)
    f.tortuosity_used = filtration::kozeny_tortuosity(f.tortuosity_geometric, m.flow.tortuosity);
}

}  // namespace

// the particles are read by id (particle_order.h): the sums run in the same order for any
// storage order, and in_cake is by id. the union-find and the profiles run on this thread;
// only per-particle copies use the pool.
void analysis_stage(const Model& m, State& s, ThreadPool* pool) {
  FlowState& f = s.flow;
  const int n = m.n;
  if (static_cast<int>(s.in_cake.size()) != n) {
    s.in_cake.assign(n, 0);
    s.z_scratch.assign(n, 0.0);
  }
  // cake: particles connected to the medium through contacts (a surface gap of at most
  // 2 % of d, since the near list carries a skin), moving slower than half the speed at
  // which the liquid carries suspended particles (cake.h).
  const std::span<const Vec3> x = positions_by_id(s);
  filtration::CakeInput in;
  in.x = x;
  in.v = velocities_by_id(s);
  in.r = m.radius;
  in.contacts = {s.near.offset, s.near.j, slot_particle_ids(s)};
  in.lx = m.lx;
  in.ly = m.ly;
  filtration::CakeParams p;
  p.wall_tol = 0.02 * m.d_mean;
  p.gap_tol = 0.02 * m.d_mean;
  // once the surface has met the cake no liquid carries anything: no speed criterion
  p.max_speed = f.surface_met_cake ? INFINITY : 0.5 * carrier_speed(m, f);
  if (s.cake_scratch.parent.capacity() < static_cast<size_t>(n))
    s.cake_scratch.reserve(n, m.liquid_height0 + m.d_max, m.d_mean, p);
  const filtration::CakeResult c = filtration::detect_cake(in, p, s.cake_scratch, s.in_cake);
  f.cake_particles = c.count;
  f.cake_height = c.height;
  f.cake_top = c.count ? c.top : 0;
  f.cake_porosity = c.count ? c.porosity : 0;

  // porosity profile of the cake particles in layers of half a diameter. a layer wholly
  // above the cake surface h_c is suspension (eps = 1: superficial u for the drag, no
  // resistance); the layer that h_c cuts keeps its porosity (interstitial velocity for
  // the drag) and adds its part below h_c to R_c.
  f.profile_dz = 0.5 * m.d_mean;
  const int layers = std::max(1, static_cast<int>(std::ceil(m.liquid_height0 / f.profile_dz)));
  if (static_cast<int>(f.porosity_profile.size()) != layers) {
    f.porosity_profile.assign(layers, 1.0);
    s.sauter_profile.assign(layers, 0.0);
  }
  for_particles(pool, n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) s.z_scratch[i] = x[i].z();
  });
  const filtration::SphereSet set{s.z_scratch, m.radius, s.in_cake};
  const filtration::Slabs slabs{0.0, f.profile_dz, layers};
  filtration::porosity_profile(set, m.lx, m.ly, slabs, {f.porosity_profile, s.sauter_profile, {}});
  for (int k = 0; k < layers; ++k)
    if (k * f.profile_dz >= c.height) f.porosity_profile[k] = 1.0;

  // cake resistance from the profile (kozeny-carman per layer, in series)
  update_measured_tortuosity(m, s, x);
  if (m.on.flow && c.count > 0) {
    filtration::ResistanceParams rp;
    rp.kc.k0 = m.flow.k0;
    rp.kc.tau = f.tortuosity_used;
    f.cake_resistance = filtration::cake_resistance(f.porosity_profile, s.sauter_profile, 0.0,
                                                    f.profile_dz, c.height, rp);
  } else {
    f.cake_resistance = 0;
  }
}

}  // namespace magfilt
