// step/force_stage.h: the force stage of a step: F and torque on every particle from the terms
// the model holds (terms/lists.h: body terms, walls, the near pair loop, the held far
// dipole part).
#pragma once

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// the per-particle work of an integrator run inside the force stage's own passes, so the
// state streams through memory fewer times (integrate_verlet.h): open(m, s, begin, end)
// advances storage indices [begin, end) before their forces are evaluated (it may move
// them: it runs before anything reads another particle's position); close(m, s, begin, end)
// is called once for every particle, on runs of storage indices whose forces and torques
// are complete. both must touch only the particles they are given.
using RangeFn = void (*)(const Model&, State&, int, int);
struct StepEnds {
  RangeFn open = nullptr;
  RangeFn close = nullptr;
};

// computes s.f (and s.torque with rotation) at the current s.x, s.v, s.omega, on the
// caller's pool (nullptr: this thread). commit_history == false evaluates without
// changing per-contact history (predictors). with ends: ends->open first moves the
// particles, ends->close finishes each one after its forces (a whole velocity Verlet step
// in two passes over the state). bit-identical for any pool size and storage order.
void compute_forces(const Model& m, State& s, double dt, bool commit_history,
                    ThreadPool* pool = nullptr, const StepEnds* ends = nullptr);

// the far dipole part (terms/dipole.h) into s.f_far at the current positions and moments.
void compute_far_forces(const Model& m, State& s, ThreadPool* pool = nullptr);

// fluid velocity seen by the drag at height z (u/eps in the cake, u above;
// docs/physics.md "Force laws").
Vec3 fluid_velocity(const Model& m, const FlowState& f, double z);

}  // namespace magfilt
