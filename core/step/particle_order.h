// particle_order.h: the storage order of the state (state.h "storage order"). the state
// may hold particle id[i] at storage index i; these functions set, change and undo that
// order, and read the particles by id for the analysis and the output.
#pragma once

#include <span>
#include <vector>

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// storage in id order (id[i] == i) with the per-particle constants copied from the model;
// make_state() and restore_checkpoint() call it. reserves the re-sort scratch when the
// model re-sorts (no step allocates).
void init_storage(const Model& m, State& s);

// the storage order s.id (a permutation of the ids) applied: index_of, and the per-particle
// constants copied from the model in that order (init_storage, restore_checkpoint).
void apply_storage_order(const Model& m, State& s);

// re-sorts the state: storage index p afterwards holds what index order[p] held (order is
// a permutation of 0..n-1). every per-particle array moves with its particle (x, v,
// forces, rotation, wall springs, moments, integrator history, list build positions, the
// held far force, the constants); slot_id and the far list are the caller's (their
// indices are storage indices: the near-list build sets slot_id to the identity and the
// far list is rebuilt). O(n), on the pool when given, no allocation after init_storage().
void permute_storage(State& s, const std::vector<int>& order, ThreadPool* pool = nullptr);

// re-sorts the state back into id order (storage index i holds particle i), for the
// outputs at the end of a run; the lists stay valid (slot_id re-mapped, the far list
// rebuilt at the current positions), so stepping may go on with the same results.
// allocates.
void restore_id_order(const Model& m, State& s);

// whether storage index i holds particle i for every i
inline bool storage_in_id_order(const State& s) {
  for (int i = 0; i < static_cast<int>(s.id.size()); ++i)
    if (s.id[i] != i) return false;
  return true;
}

// the positions / velocities by particle id: the state's own array in id order, else a
// copy into s.x_by_id / s.v_by_id (sized once).
std::span<const Vec3> positions_by_id(State& s);
std::span<const Vec3> velocities_by_id(State& s);

// slot -> particle id of the near list (the cake's contact graph), in s.slot_pid
std::span<const int> slot_particle_ids(State& s);

}  // namespace magfilt
