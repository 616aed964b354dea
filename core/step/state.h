// state.h: the mutable state of a run. hot per-particle arrays first (read every step,
// one array per quantity), per-contact history inside the neighbour lists, cold
// diagnostics last. sized once by make_state(); a step never allocates.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/filtration/cake.h"
#include "core/filtration/tortuosity.h"
#include "core/model/model.h"

namespace magfilt {

// a neighbour list in CSR form. entry k of row i is the image of j[k] shifted by
// (sx[k] lx, sy[k] ly, 0): r_ij = x_i - (x_j + shift).
//   far list (dipole, mutual moments): FULL (both directions), rows and j are particle
//     ids; every i sums its own entries (thread-count independent).
//   near list (contact, DLVO, near dipole): HALF (each pair image once, Newton's third
//     law), rows and j are SLOTS of the spatial order State::slot_id; an entry of row p
//     has j > p, or j == p with a positive shift (a particle's own periodic image).
//     rev_offset/rev_k list, per slot q, the entries k whose partner is q (increasing
//     k), and first_row[q] the lowest row holding one (n when none): a block of rows
//     (one thread's) completes the sums of the slots no earlier row reaches, the others
//     are gathered through rev_k in the order one block adds them (pair_loop.cc), so
//     sums are bit-identical for any thread count.
struct PairList {
  std::vector<int> offset;  // rows + 1
  std::vector<int> j;
  std::vector<int8_t> sx, sy;
  // per-contact tangential displacement (paper eq. 15), seen from the row's particle;
  // near list with friction only. one per contact.
  std::vector<Vec3> hist;
  std::vector<int> rev_offset, rev_k;  // near list: entries by partner (rows + 1, size())
  std::vector<int> first_row;          // near list: lowest row reaching each slot (rows)
  std::vector<int> row;                // near list: the row of each entry (size())
  // near list: the entries reaching more than rows/2 slots ahead (across a periodic side)
  // reach slots >= sweep_tail only, from rows < wrap_rows_end; every other entry reaches at
  // most sweep_reach slots ahead of its row (the force stage's lagged sweep and its blocks'
  // sums, force_stage.cc)
  int sweep_tail = 0, sweep_reach = 0, wrap_rows_end = 0;
  double cutoff = 0;  // list radius = interaction cut-off + skin [m]
  int builds = 0;
  void clear_entries() {
    j.clear();
    sx.clear();
    sy.clear();
    hist.clear();
  }
  int size() const { return static_cast<int>(j.size()); }
};

// what the pair loop reads of the particles, by slot (the spatial order of the last list
// build): positions, velocities and spins, radii and masses. with the state stored in the
// slots' order (State::slots_are_storage) these are the state's own arrays, read in place;
// else copies gathered by slot at every force evaluation (pair_loop.cc gather_slots).
struct SlotView {
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* w = nullptr;  // rotation on only
  const double* a = nullptr;
  const double* mass = nullptr;
  const Vec3* mom = nullptr;  // dipoles on only
};

// the slots' copies and the pair sums of the near loop (pair_loop.h).
struct PairScratch {
  // gathered by slot when the state is not in the slots' order (x: also the list build's
  // positions by slot)
  std::vector<Vec3> x, v, w, mom;
  std::vector<double> a, mass;  // radius and mass by slot (set at list builds)
  std::vector<Vec3> f, t;       // pair force and torque per slot, zero outside a pass
  // the rows' own sums (force, torque per slot, zero outside a pass; kept for
  // reduce_pairs where an earlier block reaches the slot), and on threads the per-entry
  // results (force on the row particle, n x F_t) of the slots an earlier block reaches
  // (only those are written)
  std::vector<Vec3> own_f, own_t;
  std::vector<Vec3> ef, ec;
  // per slot, set where a contact added to f, t or own_f, own_t in this pass (contact-only
  // rows): an unset slot's sums are zero, and its finish reads none of them
  std::vector<uint8_t> touched;
};

// the entries one chunk of rows found at a threaded near-list build, before they are
// copied into the list in row order (near_list.cc).
struct NearChunk {
  std::vector<int> j;
  std::vector<int8_t> sx, sy;
};

// flow and cake quantities (updated at the flow / analysis intervals).
struct FlowState {
  double liquid_height = 0;    // [m]
  double filtrate_volume = 0;  // [m^3]
  double u = 0;                // superficial velocity [m/s]
  double u0 = 0;               // first superficial velocity, for stop.min_rate_fraction
  double pressure = 0;         // [Pa]
  double cake_resistance = 0;  // R_c [1/m]
  double cake_height = 0;      // [m]
  double cake_porosity = 0;
  int64_t cake_particles = 0;
  double tortuosity_used = 0;
  // highest cake particle top above the medium [m]: the liquid surface stops there
  double cake_top = 0;
  // last nonzero superficial velocity [m/s] (the speed criterion of the cake detection)
  double u_drive = 0;
  // set when the falling surface reached the cake top (medium without cake): the
  // interpolated time within the flow interval [s] (cake formation ends, docs/physics.md §6.4)
  bool surface_met_cake = false;
  double t_surface_meets_cake = 0;
  // measured geometric tortuosity (process.measured_tortuosity) and the cake height at
  // which it was measured [m]; scratch grows with the cake, not every step
  double tortuosity_geometric = 0;
  double tortuosity_at_height = 0;
  filtration::TortuosityScratch tortuosity_scratch;
  // porosity profile of the bed for the interstitial fluid velocity (docs/physics.md §6.5)
  double profile_dz = 0;
  std::vector<double> porosity_profile;
};

// the per-particle constants of Model (radius, mass, ...), in the state's storage order.
struct ParticleProps {
  std::vector<double> radius, mass, inv_mass, inv_inertia, drag_coef, moment;
};

// movable, not copyable: a run has one state (threads are the caller's, step.h).
//
// storage order: every per-particle array of the state (x, v, ..., props, the far list's
// rows and entries) is indexed by a storage index i, which holds particle id[i]. with
// Model::spatial_storage the state is re-sorted into the spatial order of the near list
// at list builds (particle_order.h), so the pair loop, the integrator and the threads'
// shares walk memory in order; else i == id. the order is invisible in the results:
// every sum over particles runs in an order that depends on the ids only (the near list's
// slots by (cell, id), far-list entries by id, analysis and output by id), so a run gives
// the same bits in either storage order. Model's per-particle tables stay by id.
struct State {
  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  State(State&&) = default;
  State& operator=(State&&) = default;

  // storage index -> particle id, and its inverse (particle id -> storage index)
  std::vector<int> id, index_of;
  ParticleProps props;

  // hot: positions, velocities, forces (and rotation when on)
  std::vector<Vec3> x, v, f;
  std::vector<Vec3> omega, torque;
  // tangential history against the filter medium and the liquid surface (per particle)
  std::vector<Vec3> wall_hist, top_hist;
  // which of those may be nonzero (bit 0 wall_hist, bit 1 top_hist): the force stage reads
  // a history only where its particle touches the wall or its bit is set (force_stage.cc)
  std::vector<uint8_t> wall_touch;
  // with rotation: 1 where torque[i] may be nonzero, 0 only where it is +0 in every
  // component. a particle that no wall and no pair turned skips its spin's kicks and its
  // torque's reset (force_stage.cc, integrate_verlet.h), so a free particle's rotation costs
  // no memory traffic; a reader that ignores the flag reads the same zeros
  std::vector<uint8_t> torque_set;
  // particles per group of that test: a group with no torque set is skipped whole, the
  // others run as one dense loop (a +0 torque adds +0)
  static constexpr int kSpinGroup = 8;
  // f(b, e) for each group [b, e) of [begin, end) in which a torque may be set
  template <class F>
  void for_torque_groups(int begin, int end, F&& f) const {
    for (int b = begin; b < end; b += kSpinGroup) {
      const int e = b + kSpinGroup < end ? b + kSpinGroup : end;
      if (any_torque(b, e)) f(b, e);
    }
  }
  // whether any torque of [begin, end) may be set (end - begin <= kSpinGroup)
  bool any_torque(int begin, int end) const {
    if (end - begin == kSpinGroup) {
      uint64_t g;
      std::memcpy(&g, torque_set.data() + begin, sizeof g);
      return g != 0;
    }
    for (int i = begin; i < end; ++i)
      if (torque_set[i]) return true;
    return false;
  }
  // magnetic moments (FIXED: along the field; MUTUAL: iterated) and the local fields
  std::vector<Vec3> m, h_scratch;
  laws::MutualResult mutual;

  // integrator history (multistep schemes): previous accelerations / derivatives.
  std::vector<Vec3> a1, a2, aw1, aw2;  // a(t-dt), a(t-2dt), alpha(t-dt), alpha(t-2dt)
  std::vector<Vec3> v1, v2;            // v(t-dt), v(t-2dt)
  std::vector<Vec3> xs, vs, ws;        // scratch copies for predictor-corrector schemes
  int history_steps = 0;               // how many past steps the history holds

  // neighbour lists and the positions at the last build (for the skin criterion)
  PairList near, far;
  std::vector<Vec3> x_at_build, x_at_far_build;
  // the skin criterion (neighbor.h lists_need_rebuild) as the force stage found it, for the
  // start of step moved_step (-1: not known; the criterion is then evaluated)
  int64_t moved_step = -1;
  bool moved = false;
  // an upper bound of the largest displacement since the last near-list build [m]: the
  // exact criterion (a pass over x and x_at_build) is evaluated only once it exceeds
  // skin/2. the force stage adds each step's largest drift dt |v| as it moves the
  // particles; infinite when something else moved them (the criterion then sets it)
  double skin_travel = std::numeric_limits<double>::infinity();
  std::vector<int> cell_head, cell_next;  // cell-list scratch
  std::vector<int> wrap_sx, wrap_sy;      // box lengths each particle moved by at the last wrap
  // spatial order of the near list (cells, particle ids increasing within a cell, at the
  // last build): slot -> storage index; the identity right after a spatial re-sort.
  std::vector<int> slot_id;
  std::vector<int> slot_of;        // its inverse: storage index -> slot
  bool slots_are_storage = false;  // slot_id[p] == p for every slot (set at list builds)
  std::vector<int> cell_start;     // slots of each cell (cell order), cells + 1
  std::vector<int> carry_off;      // history carry-over: old contacts by lower particle id (n + 1)
  std::vector<int> carry_j;        //   the other id, its shift, the spring seen from the lower id
  std::vector<int8_t> carry_sx, carry_sy;
  std::vector<Vec3> carry_h;
  std::vector<NearChunk> near_chunks;  // threaded near-list builds (sized at the first one)
  PairScratch pair;

  // long-range dipole part held between its updates (multiple time stepping, paper 3.2):
  // the far force on each particle [N], evaluated every Model::dipole_far_every steps
  std::vector<Vec3> f_far;
  int64_t far_step = -1;  // step of the last far evaluation (-1: none yet)

  // time
  double t = 0;
  int64_t step = 0;

  FlowState flow;

  // cake analysis scratch (sized once). the analysis reads the particles by id
  // (particle_order.h by_id), and in_cake is by particle id.
  filtration::CakeScratch cake_scratch;
  std::vector<uint8_t> in_cake;
  std::vector<double> z_scratch, sauter_profile;
  std::vector<Vec3> x_by_id, v_by_id;  // copies by id when the storage order is spatial
  std::vector<int> slot_pid;           // slot -> particle id (the cake's contact graph)
  // a re-sort's scratch, one per thread (particle_order.cc permute_storage): an array's
  // old values while its thread permutes it
  struct PermuteScratch {
    std::vector<Vec3> vec;
    std::vector<double> scalar;
    std::vector<int> integer;
    std::vector<uint8_t> byte;
  };
  std::vector<PermuteScratch> permute_parts;

  // diagnostics
  double max_overlap_rel = 0;     // largest overlap / smaller diameter at the last force call
  int64_t swept_block_steps = 0;  // force calls whose threaded rows swept their blocks in one job
  double kinetic_energy = 0;
  std::vector<double> energy_terms;  // its terms by storage index, when on the pool (2 n)
};

}  // namespace magfilt
