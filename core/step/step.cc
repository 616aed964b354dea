#include "core/step/step.h"

#include "core/step/force_stage.h"
#include "core/step/integrate.h"
#include "core/step/neighbor.h"
#include "core/step/parallel.h"

namespace magfilt {

// summed by particle id (the same bits in any storage order). on the pool the terms are
// computed by chunks of storage indices, kept by storage index and summed here in id order
// (the same bits for any thread count)
double kinetic_energy(const Model& m, State& s, ThreadPool* pool) {
  // the terms of particle id, stored at index i
  auto translation = [&](int id, int i) { return 0.5 * m.mass[id] * s.v[i].squaredNorm(); };
  auto rotation = [&](int id, int i) { return 0.5 / m.inv_inertia[id] * s.omega[i].squaredNorm(); };
  double e = 0;
  if (!pool || pool->chunks_for(m.n) <= 1) {
    for (int id = 0; id < m.n; ++id) e += translation(id, s.index_of[id]);
    if (m.on.rotation)
      for (int id = 0; id < m.n; ++id) e += rotation(id, s.index_of[id]);
    return e;
  }
  // the terms by storage index (each thread reads and writes the particles of its own
  // share, in memory order: no cache line written by two threads), summed by id
  std::vector<double>& t = s.energy_terms;
  t.resize(static_cast<size_t>(m.on.rotation ? 2 : 1) * m.n);
  for_particles(pool, m.n, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) t[i] = translation(s.id[i], i);
    if (m.on.rotation)
      for (int i = begin; i < end; ++i) t[m.n + i] = rotation(s.id[i], i);
  });
  for (int id = 0; id < m.n; ++id) e += t[s.index_of[id]];
  if (m.on.rotation)
    for (int id = 0; id < m.n; ++id) e += t[m.n + s.index_of[id]];
  return e;
}

void update_moments(const Model& m, State& s) {
  if (!m.on.mutual_dipole) return;
  const PairList& L = s.far;
  laws::NeighborCsr csr{L.offset, L.j, L.sx, L.sy, m.lx, m.ly};
  laws::MutualOptions opt;
  opt.tol = m.mag.mutual_tol;
  opt.max_iterations = m.mag.mutual_max_iter;
  opt.cutoff = m.dipole_cutoff;
  opt.warm_start = s.step > 0;
  s.mutual = laws::solve_mutual_moments(s.x, s.props.mass, m.mag.h0 * m.mag.dir, m.mag.law, csr,
                                        opt, s.m, s.h_scratch);
}

void initialize(const Model& m, State& s, ThreadPool* pool) {
  rebuild_lists(m, s, pool);
  update_moments(m, s);
  analysis_stage(m, s, pool);
  if (m.on.flow) flow_stage(m, s);
  s.far_step = -1;
  compute_forces(m, s, m.dt, false, pool);
  s.kinetic_energy = kinetic_energy(m, s, pool);
}

void step(const Model& m, State& s, ThreadPool* pool) {
  // neighbour lists: skin criterion at its interval
  if (s.step % m.every_neighbor == 0 && lists_need_rebuild(m, s, pool)) rebuild_lists(m, s, pool);
  // magnetic moments at their interval (paper 3.2 "updating the magnetic moments")
  if (m.on.mutual_dipole && s.step % m.every_moment == 0) update_moments(m, s);
  // positions, velocities, and forces at the new state
  integrate_step(m, s, pool);
  s.t += m.dt;
  ++s.step;
  // liquid flow: filtrate and surface every step (so a sample's V and surface belong to
  // its time), the velocity from the cake resistance at its interval
  if (m.on.flow) {
    advance_filtrate(m, s);
    if (s.step % m.every_flow == 0) flow_stage(m, s);
  }
  // cake surface, porosity (paper: "analyzing the filtration results"): the flow's cake
  // resistance and stop condition need it at its interval; a scene without flow uses it
  // only for its samples and result (api.cc runs it there)
  if (m.on.flow && s.step % m.every_analysis == 0) analysis_stage(m, s, pool);
}

}  // namespace magfilt
