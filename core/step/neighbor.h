// neighbor.h: cell list + Verlet list with a skin and periodic images in x and y
// (paper 3.2 "detecting neighbouring particles").
#pragma once

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

class ThreadPool;

// wrap x and y of every particle into [0, lx) x [0, ly). only called at list builds, so
// the image shifts stored in the lists stay valid between builds. records the shift of
// each particle (s.wrap_sx, s.wrap_sy) for the history carry-over of the next build.
void wrap_positions(const Model& m, State& s, ThreadPool* pool = nullptr);

// the far list holds each pair once (row of the lower id) when only the far dipole pass
// reads it: fixed moments. the mutual moments' field sums read it from both sides.
inline bool far_list_is_half(const Model& m) { return m.on.dipole && !m.on.mutual_dipole; }

// builds the list `list` (rows and entries are storage indices) with every pair whose
// centre distance is below reach(i, j) + skin, where reach = a_i + a_j + extra. entries of
// each i are sorted by (id of j, sx, sy). the far (dipole) list: FULL (both directions),
// or, when far_list_is_half(m), only the entries whose partner has a higher id (a bead's
// own periodic images are left out: their forces cancel, terms/dipole.h).
void build_pair_list(const Model& m, State& s, PairList& list, double extra);

// builds the HALF near list s.near (state.h) in the spatial order of the cells (s.slot_id)
// with reach a_i + a_j + m.near_gap + skin. keeps one tangential spring per contact that
// stays in the list (it survives rebuilds, re-sorts and periodic wraps). no allocation
// after reserve_lists() and, with a pool, the first build. the rows' search and the
// springs run on the pool; the list is the same for any thread count. resort: the state
// is re-sorted into the list's spatial order first (particle_order.h), slot == index.
void build_near_list(const Model& m, State& s, ThreadPool* pool = nullptr, bool resort = false);

// the pair loop's per-slot constants (radius, mass) from the slot order, and its copies
// of the moving quantities when the state is not stored in the slots' order (state.h
// PairScratch); build_near_list and a restored checkpoint call it.
void size_slots(const Model& m, State& s);

// the near list's entries by partner (rev_offset, rev_k) and the first row reaching each
// slot (first_row), from its rows (state.h PairList); build_near_list and a restored
// checkpoint call it. scratch: n ints. on the pool when given (the same index).
void index_partners(PairList& near, int n, std::vector<int>& scratch, ThreadPool* pool = nullptr);

// the tangential spring of the contact of particles (ids) i and j, seen from i (zero when
// they are not in contact); for tests and diagnostics, O(list size).
Vec3 contact_spring(const State& s, int i, int j);

// largest displacement since the last build > skin/2: the lists must be rebuilt. on the
// pool when given; the answer the force stage found for this step (s.moved_step) when it
// moved the particles itself.
// evaluated here, it also sets s.skin_travel to the largest displacement.
bool lists_need_rebuild(const Model& m, State& s, ThreadPool* pool = nullptr);

// the largest squared displacement since the last build over storage indices [begin, end)
double max_displacement2(const State& s, int begin, int end);

// whether a particle of storage indices [begin, end) moved more than skin/2 since the last
// build (the criterion of lists_need_rebuild over a part of the particles)
bool moved_beyond_half_skin(const Model& m, const State& s, int begin, int end);

// the largest squared displacement over the state, on the pool when given (max is exact:
// any partition gives the same value)
double max_displacement2(const State& s, ThreadPool* pool);

// the exact skin criterion over the state (the largest displacement since the last build >
// skin/2), which also sets s.skin_travel to that displacement; on the pool when given.
bool beyond_half_skin(const Model& m, State& s, ThreadPool* pool = nullptr);

// reserves every list, its scratch and the cell grid for the densest state the scene can
// reach (a random close packing, solid fraction 0.64, over the whole liquid height), so
// that no later build allocates. called once by make_state().
void reserve_lists(const Model& m, State& s);

// rebuilds every list the model uses and records the build positions. with
// Model::spatial_storage the state is re-sorted into the near list's order first when the
// far list is rebuilt too (or there is none).
void rebuild_lists(const Model& m, State& s, ThreadPool* pool = nullptr);

}  // namespace magfilt
