// pair_loop.h: the near pair loop over the half neighbour list (each pair once, Newton's
// third law), generated from the term list (terms/lists.h): one instantiation per set of
// active terms, so a term the scene does not use is not in the loop at all.
#pragma once

#include "core/model/model.h"
#include "core/step/force_stage.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// gathers the slots (positions, velocities, spins, moments in the list's spatial order)
// for slots [begin, end) (pair_loop.cc), unless the state is stored in the slots' order.
void gather_slots(const Model& m, State& s, int begin, int end);

// the particles as the pair loop reads them by slot: the state's arrays in place, or the
// gathered copies.
SlotView slot_view(const State& s);

// rows [begin, end) of the near list, one block of a pass (any partition of [0, n) into
// blocks gives the same bits). the force of an entry goes to its partner's slot sum
// s.pair.f, t at once when the partner q is in the block and no row before the block
// reaches it (s.near.first_row[q] >= begin); else it is kept per entry (s.pair.ef, ec)
// for reduce_pairs(), with the row's own sum (own_f, own_t). a slot whose sum the block
// completes is added to s.f, s.torque of its particle, and close (when given: the state
// stored in the slots' order, slot == storage index) finishes it, on runs of slots.
// one block [0, n) keeps nothing. raises max_overlap.
void pair_rows(const Model& m, State& s, double dt, bool commit, int begin, int end,
               double& max_overlap, RangeFn close = nullptr);

// rows [from, to) of the block [begin, end) (begin <= from <= to <= end): the block's rows
// in parts, in order, give the bits of pair_rows over the block. before a part, every slot
// its entries reach must hold this step's positions and velocities.
void pair_rows_part(const Model& m, State& s, double dt, bool commit, int begin, int end, int from,
                    int to, double& max_overlap, RangeFn close = nullptr);

// the slots [from, to) of the block that starts at `begin` that a row before the block
// reaches: their sums from the kept per-entry results, in the order one block adds them
// (bit-identical), added to s.f and s.torque; then close. after every row reaching them.
void reduce_pairs(const Model& m, State& s, int begin, int from, int to, RangeFn close = nullptr);

}  // namespace magfilt
