#include "core/step/particle_order.h"

#include <algorithm>
#include <numeric>
#include <type_traits>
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
    s.permute_parts.resize(std::max(1, m.threads));
    for (State::PermuteScratch& p : s.permute_parts) {
      p.vec.reserve(n);
      p.scalar.reserve(n);
      p.integer.reserve(n);
      p.byte.reserve(n);
    }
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
void permute_one(std::vector<T>& a, std::vector<T>& scratch, const std::vector<int>& order) {
  const int n = static_cast<int>(order.size());
  scratch.resize(n);
  for (int p = 0; p < n; ++p) scratch[p] = a[order[p]];
  a.swap(scratch);
}

// a thread's scratch for an array of this element type
std::vector<Vec3>& scratch_for(State::PermuteScratch& sc, const std::vector<Vec3>&) {
  return sc.vec;
}
std::vector<double>& scratch_for(State::PermuteScratch& sc, const std::vector<double>&) {
  return sc.scalar;
}
std::vector<int>& scratch_for(State::PermuteScratch& sc, const std::vector<int>&) {
  return sc.integer;
}
std::vector<uint8_t>& scratch_for(State::PermuteScratch& sc, const std::vector<uint8_t>&) {
  return sc.byte;
}

}  // namespace

void permute_storage(State& s, const std::vector<int>& order, ThreadPool* pool) {
  // every array the model uses (sized n), each permuted whole by one thread through that
  // thread's scratch, in one job: the arrays go to the threads largest first, each to
  // the one with the fewest bytes so far (a copy: any assignment gives the same state)
  const size_t n = order.size();
  struct Array {
    void (*permute)(void*, State::PermuteScratch&, const std::vector<int>&);
    void* a;
    size_t bytes;
  };
  constexpr int kMaxArrays = 32;
  Array arrays[kMaxArrays];
  int count = 0;
  auto add = [&](auto& a) {
    using V = std::remove_reference_t<decltype(a)>;
    if (a.size() != n || n == 0) return;  // an array the model does not use
    arrays[count++] = {[](void* v, State::PermuteScratch& sc, const std::vector<int>& o) {
                         V& arr = *static_cast<V*>(v);
                         permute_one(arr, scratch_for(sc, arr), o);
                       },
                       &a, n * sizeof(typename V::value_type)};
  };
  for (auto* a :
       {&s.x, &s.v, &s.f, &s.omega, &s.torque, &s.wall_hist, &s.top_hist, &s.m, &s.h_scratch, &s.a1,
        &s.a2, &s.aw1, &s.aw2, &s.v1, &s.v2, &s.x_at_build, &s.x_at_far_build, &s.f_far})
    add(*a);
  ParticleProps& pp = s.props;
  for (auto* a : {&pp.radius, &pp.mass, &pp.inv_mass, &pp.inv_inertia, &pp.drag_coef, &pp.moment})
    add(*a);
  for (auto* a : {&s.id, &s.wrap_sx, &s.wrap_sy}) add(*a);
  add(s.wall_touch);
  add(s.torque_set);
  if (s.permute_parts.empty()) s.permute_parts.resize(1);  // a state stored by id
  const int parts =
      std::min({pool ? pool->threads() : 1, count, static_cast<int>(s.permute_parts.size())});
  int part_of[kMaxArrays];
  if (parts <= 1) {
    for (int k = 0; k < count; ++k) arrays[k].permute(arrays[k].a, s.permute_parts[0], order);
  } else {
    int by_size[kMaxArrays];
    for (int k = 0; k < count; ++k) by_size[k] = k;
    std::stable_sort(by_size, by_size + count,
                     [&](int a, int b) { return arrays[a].bytes > arrays[b].bytes; });
    size_t load[kMaxArrays] = {};
    for (int r = 0; r < count; ++r) {
      const int k = by_size[r];
      const int p = static_cast<int>(std::min_element(load, load + parts) - load);
      part_of[k] = p;
      load[p] += arrays[k].bytes;
    }
    auto run = [&](int, int begin, int end) {
      for (int p = begin; p < end; ++p)
        for (int k = 0; k < count; ++k)
          if (part_of[k] == p) arrays[k].permute(arrays[k].a, s.permute_parts[p], order);
    };
    pool->for_ranges(parts, run, 1);
  }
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
