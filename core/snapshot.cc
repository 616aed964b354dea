// snapshot.cc: particle snapshots (snapshot.h).
#include "core/snapshot.h"

#include <cmath>
#include <limits>

namespace magfilt {

namespace {
bool has_fixed_moments(const Model& m) {
  if (static_cast<int>(m.moment.size()) != m.n) return false;
  for (double x : m.moment)
    if (x != 0) return true;
  return false;
}
}  // namespace

v1::Snapshot take_snapshot(const Model& m, const State& s, int64_t seq, bool final) {
  v1::Snapshot out;
  out.set_seq(seq);
  out.set_t_s(s.t);
  out.set_step(s.step);
  out.set_final(final);
  out.set_particle_count(m.n);
  out.set_first_index(0);
  const int n = m.n;
  out.mutable_ids()->Reserve(n);
  out.mutable_diameters_m()->Reserve(n);
  out.mutable_positions_m()->Reserve(3 * n);
  out.mutable_velocities_m_per_s()->Reserve(3 * n);
  // the moments the dipole terms iterate, else the fixed ones along the field (a field
  // gradient without dipole interaction), else none
  const bool held = static_cast<int>(s.m.size()) == n;
  const bool moments = n > 0 && (held || has_fixed_moments(m));
  if (moments) out.mutable_moments_a_m2()->Reserve(3 * n);
  std::string cake(static_cast<size_t>(n), '\0');
  // by particle id, wherever the state stores it (core/step/particle_order.h)
  for (int id = 0; id < n; ++id) {
    const int i = s.index_of[id];
    out.add_ids(id);
    out.add_diameters_m(2 * m.radius[id]);
    for (int k = 0; k < 3; ++k) out.add_positions_m(s.x[i][k]);
    for (int k = 0; k < 3; ++k) out.add_velocities_m_per_s(s.v[i][k]);
    if (moments) {
      const Vec3 mi = held ? s.m[i] : Vec3(m.moment[id] * m.mag.dir);
      for (int k = 0; k < 3; ++k) out.add_moments_a_m2(mi[k]);
    }
    if (id < static_cast<int>(s.in_cake.size()) && s.in_cake[id]) cake[id] = 1;
  }
  out.set_in_cake(std::move(cake));
  return out;
}

double snapshot_count(const Model& m) {
  const double periodic =
      m.snapshot_interval > 0 ? std::floor(m.end_time / m.snapshot_interval + 1e-9) + 1 : 0;
  return periodic + 1;
}

double snapshot_bytes(const Model& m) {
  // packed fields: ids as varints (at most 4 bytes below 2^28), 8 bytes per double,
  // one byte per cake flag; the header and the field tags and lengths about 64 bytes
  const double id_bytes = m.n < 128 ? 1 : m.n < 16384 ? 2 : m.n < 2097152 ? 3 : 4;
  const double doubles = 1 + 3 + 3 + (m.on.dipole || has_fixed_moments(m) ? 3 : 0);
  return 64 + m.n * (id_bytes + 8 * doubles + 1);
}

double next_snapshot_time(const Model& m, double t) {
  if (!(m.snapshot_interval > 0)) return std::numeric_limits<double>::infinity();
  // the grid point after t (a point within a millionth of the interval counts as taken)
  const double k = std::floor(t / m.snapshot_interval + 1e-6) + 1;
  return k * m.snapshot_interval;
}

}  // namespace magfilt
