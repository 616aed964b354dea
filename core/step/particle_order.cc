#include "core/step/particle_order.h"

#include <algorithm>
#include <numeric>
#include <utility>

#include "core/step/neighbor.h"
#include "core/step/parallel.h"

namespace magfilt {

void init_storage(const Model& m, State& s) {
  const int n = m.n;
  s.id.resize(n);
  std::iota(s.id.begin(), s.id.end(), 0);
  apply_storage_order(m, s);
  if (m.spatial_storage) {
    s.permute_scratch.reserve(n);
    s.permute_scalar.reserve(n);
    s.permute_int.reserve(n);
    s.permute_byte.reserve(n);
    s.x_by_id.reserve(n);
    s.v_by_id.reserve(n);
  }
  s.slot_pid.reserve(n);
}

void apply_storage_order(const Model& m, State& s) {
  const int n = static_cast<int>(s.id.size());
  s.index_of.resize(n);
  for (int i = 0; i < n; ++i) s.index_of[s.id[i]] = i;
  ParticleProps& pp = s.props;
  for (auto [to, from] : {std::pair{&pp.radius, &m.radius},
                          {&pp.mass, &m.mass},
                          {&pp.inv_mass, &m.inv_mass},
                          {&pp.inv_inertia, &m.inv_inertia},
                          {&pp.drag_coef, &m.drag_coef},
                          {&pp.moment, &m.moment}}) {
    to->resize(from->size());
    for (size_t i = 0; i < from->size(); ++i) (*to)[i] = (*from)[s.id[i]];
  }
}

namespace {

// a[p] = old a[order[p]] through the scratch (swapped in: its storage becomes the array's)
template <class T>
void permute_one(std::vector<T>& a, std::vector<T>& scratch, const std::vector<int>& order,
                 ThreadPool* pool) {
  const int n = static_cast<int>(order.size());
  if (static_cast<int>(a.size()) != n) return;  // an array the model does not use
  scratch.resize(n);
  for_particles(pool, n, [&](int begin, int end) {
    for (int p = begin; p < end; ++p) scratch[p] = a[order[p]];
  });
  a.swap(scratch);
}

}  // namespace

void permute_storage(State& s, const std::vector<int>& order, ThreadPool* pool) {
  for (auto* a :
       {&s.x, &s.v, &s.f, &s.omega, &s.torque, &s.wall_hist, &s.top_hist, &s.m, &s.h_scratch, &s.a1,
        &s.a2, &s.aw1, &s.aw2, &s.v1, &s.v2, &s.x_at_build, &s.x_at_far_build, &s.f_far})
    permute_one(*a, s.permute_scratch, order, pool);
  ParticleProps& p = s.props;
  for (auto* a : {&p.radius, &p.mass, &p.inv_mass, &p.inv_inertia, &p.drag_coef, &p.moment})
    permute_one(*a, s.permute_scalar, order, pool);
  for (auto* a : {&s.id, &s.wrap_sx, &s.wrap_sy}) permute_one(*a, s.permute_int, order, pool);
  permute_one(s.wall_touch, s.permute_byte, order, pool);
  for (int i = 0; i < static_cast<int>(s.id.size()); ++i) s.index_of[s.id[i]] = i;
}

void restore_id_order(const Model& m, State& s) {
  if (storage_in_id_order(s)) return;
  for (int& p : s.slot_id) p = s.id[p];  // the slot's particle, now at its id
  const std::vector<int> order = s.index_of;
  permute_storage(s, order);
  s.slots_are_storage = true;
  for (int p = 0; p < static_cast<int>(s.slot_id.size()); ++p) {
    s.slot_of[s.slot_id[p]] = p;
    s.slots_are_storage = s.slots_are_storage && s.slot_id[p] == p;
  }
  if (m.on.dipole && s.far.builds > 0) {
    // the far list's rows and entries are storage indices: built again here. it holds
    // the same pairs within the cut-off (the forces sum those, by id), so the results
    // do not change; only its next rebuild may come later.
    build_pair_list(m, s, s.far, m.far_gap + m.far_skin_extra);
    s.x_at_far_build = s.x;
  }
}

namespace {
std::span<const Vec3> by_id(const State& s, const std::vector<Vec3>& a, std::vector<Vec3>& copy) {
  if (storage_in_id_order(s)) return a;
  copy.resize(a.size());
  for (size_t i = 0; i < a.size(); ++i) copy[s.id[i]] = a[i];
  return copy;
}
}  // namespace

std::span<const Vec3> positions_by_id(State& s) { return by_id(s, s.x, s.x_by_id); }
std::span<const Vec3> velocities_by_id(State& s) { return by_id(s, s.v, s.v_by_id); }

std::span<const int> slot_particle_ids(State& s) {
  s.slot_pid.resize(s.slot_id.size());
  for (size_t p = 0; p < s.slot_id.size(); ++p) s.slot_pid[p] = s.id[s.slot_id[p]];
  return s.slot_pid;
}

}  // namespace magfilt
