// step/force_stage.h: the force stage of a step: F and torque on every particle from the terms
// the model holds (terms/lists.h: body terms, walls, the near pair loop, the held far
// dipole part).
#pragma once

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// computes s.f (and s.torque with rotation) at the current s.x, s.v, s.omega, on the
// caller's pool (nullptr: this thread). commit_history == false evaluates without
// changing per-contact history (predictors). bit-identical for any pool size.
void compute_forces(const Model& m, State& s, double dt, bool commit_history,
                    ThreadPool* pool = nullptr);

// the far dipole part (terms/dipole.h) into s.f_far at the current positions and moments.
void compute_far_forces(const Model& m, State& s, ThreadPool* pool = nullptr);

// fluid velocity seen by the drag at height z (u/eps in the cake, u above;
// docs/physics.md "Force laws").
Vec3 fluid_velocity(const Model& m, const FlowState& f, double z);

}  // namespace magfilt
