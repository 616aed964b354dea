// step.h: the step sequence (paper 3.2): neighbour check, moment update, integration,
// liquid flow, cake analysis, each at its own interval. f(const Model&, State&, pool):
// the caller owns the threads (nullptr: the calling thread alone); results are
// bit-identical for any pool size.
#pragma once

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;  // core/step/parallel.h

// everything before the first step: lists, moments, flow, analysis, forces at t = 0.
void initialize(const Model& m, State& s, ThreadPool* pool = nullptr);

// one time step.
void step(const Model& m, State& s, ThreadPool* pool = nullptr);

// stages, each at its own interval (also called by initialize()).
void update_moments(const Model& m, State& s);  // mutual-dipole model (docs/physics.md §3.5)
// liquid flow (flow_stage.cc): u from the cake resistance at the flow interval; the
// filtrate volume and the liquid surface advance every step with the current u.
void flow_stage(const Model& m, State& s);
void advance_filtrate(const Model& m, State& s);
void analysis_stage(const Model& m, State& s, ThreadPool* pool = nullptr);  // analysis_stage.cc

// translational + rotational kinetic energy [J], summed by particle id (the same bits for
// any storage order and thread count); on the pool when given
double kinetic_energy(const Model& m, State& s, ThreadPool* pool = nullptr);

}  // namespace magfilt
