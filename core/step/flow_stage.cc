// flow_stage.cc: one-dimensional liquid flow (paper 2.1; docs/physics.md "Liquid flow"):
// superficial velocity through cake and medium in series, filtrate volume and the
// falling liquid surface.
//
// two parts on two time scales:
// - flow_stage(), at the flow interval: the superficial velocity u (and the pressure) from
//   the current cake resistance R_c. R_c changes only as the cake grows, slowly against a
//   step, so u is held between updates.
// - advance_filtrate(), every step: the filtrate volume and the liquid surface advance by
//   u dt. every sampled quantity (V, the surface, u) therefore belongs to the sample's
//   time, whatever the flow interval: V is the exact integral of the held u(t).
// the surface stops at the cake top (the highest cake particle, or the medium without
// cake): cake formation ends there, at a time interpolated inside the step.
#include <algorithm>

#include "core/filtration/flow.h"
#include "core/step/step.h"

namespace magfilt {

namespace {

// superficial velocity and pressure drop from the current cake resistance
// (docs/physics.md "Liquid flow": Darcy with medium and cake in series)
void update_velocity(const Model& m, FlowState& f) {
  switch (m.flow.kind) {
    case FlowKind::kConstantPressure:
      f.pressure = m.flow.dp;
      f.u = filtration::velocity_constant_pressure(m.flow.dp, m.eta, m.flow.r_m, f.cake_resistance);
      break;
    case FlowKind::kConstantRate:
      f.u = m.flow.u_const;
      f.pressure = filtration::pressure_constant_rate(f.u, m.eta, m.flow.r_m, f.cake_resistance);
      break;
    case FlowKind::kNone:
      f.u = 0;
      break;
  }
}

}  // namespace

void flow_stage(const Model& m, State& s) {
  FlowState& f = s.flow;
  if (f.surface_met_cake) {
    f.u = 0;  // no liquid left above the cake, no flow
    return;
  }
  update_velocity(m, f);
  if (f.u > 0) f.u_drive = f.u;
  if (f.u0 == 0) f.u0 = f.u;
}

void advance_filtrate(const Model& m, State& s) {
  FlowState& f = s.flow;
  if (f.surface_met_cake) return;
  // the surface cannot fall below the cake top (the medium without cake)
  const double floor = f.cake_particles > 0 ? std::max(f.cake_top, 0.0) : 0.0;
  const double room = std::max(0.0, f.liquid_height - floor);
  double dh = f.u * m.dt;
  if (dh >= room) {
    // the surface meets the cake inside this step (s.t is already the step's end)
    f.t_surface_meets_cake = s.t - m.dt + (f.u > 0 ? room / f.u : 0.0);
    f.surface_met_cake = true;
    dh = room;
  }
  // the solids stay in the box, so V = A (H_0 - h_liquid) holds exactly
  f.filtrate_volume += dh * m.lx * m.ly;
  f.liquid_height -= dh;
  if (f.surface_met_cake) f.u = 0;
}

}  // namespace magfilt
