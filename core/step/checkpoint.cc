// checkpoint.cc: State <-> bytes (checkpoint.h). Every field is written in a fixed order
// with its element count; a restored array must have the size make_state() gave it (or be
// absent when the model does not use it), and every list index must be in range.
#include "core/step/checkpoint.h"

#include <cstring>
#include <type_traits>
#include <utility>

#include "core/step/neighbor.h"
#include "core/step/particle_order.h"

namespace magfilt {

namespace {

constexpr char kMagic[8] = {'M', 'A', 'G', 'F', 'C', 'K', 'P', 'T'};
// magic, version, fingerprint, step, t, seq, payload length
constexpr size_t kHeaderBytes = 8 + 4 + 8 + 8 + 8 + 8 + 8;

inline uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v, bool used = true) {
    const uint64_t count = used ? v.size() : 0;
    pod(count);
    if (count) buf.append(reinterpret_cast<const char*>(v.data()), count * sizeof(T));
  }
  std::string buf;
};

class Reader {
 public:
  explicit Reader(std::string_view b) : b_(b) {}
  template <class T>
  T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void pod(T& v) {
    v = pod<T>();
  }
  // an array of any size
  template <class T>
  void vec_any(std::vector<T>& v, const char* what) {
    const uint64_t count = pod<uint64_t>();
    if (count > (b_.size() - pos_) / sizeof(T))
      throw CheckpointError(std::string("checkpoint truncated in ") + what);
    v.resize(count);
    if (count) std::memcpy(static_cast<void*>(v.data()), b_.data() + pos_, count * sizeof(T));
    pos_ += count * sizeof(T);
  }
  // an array make_state() sized: the same size, or absent (left as make_state() made it)
  template <class T>
  void vec_fixed(std::vector<T>& v, const char* what) {
    const size_t fresh = v.size();
    std::vector<T> tmp;
    vec_any(tmp, what);
    if (tmp.empty()) return;
    if (tmp.size() != fresh)
      throw CheckpointError(std::string("checkpoint ") + what + " holds " +
                            std::to_string(tmp.size()) + " entries, the model " +
                            std::to_string(fresh));
    v = std::move(tmp);
  }
  size_t left() const { return b_.size() - pos_; }

 private:
  void need(size_t k) {
    if (b_.size() - pos_ < k) throw CheckpointError("checkpoint truncated");
  }
  std::string_view b_;
  size_t pos_ = 0;
};

void write_list(Writer& w, const PairList& l) {
  w.vec(l.offset);
  w.vec(l.j);
  w.vec(l.sx);
  w.vec(l.sy);
  w.vec(l.hist);
  w.vec(l.rev_offset);
  w.vec(l.rev_k);
  w.pod(l.cutoff);
  w.pod(l.builds);
}

void check(bool ok, const char* what) {
  if (!ok) throw CheckpointError(std::string("checkpoint ") + what + " is inconsistent");
}

void read_list(Reader& r, PairList& l, int n, const char* name) {
  r.vec_any(l.offset, name);
  r.vec_any(l.j, name);
  r.vec_any(l.sx, name);
  r.vec_any(l.sy, name);
  r.vec_any(l.hist, name);
  r.vec_any(l.rev_offset, name);
  r.vec_any(l.rev_k, name);
  r.pod(l.cutoff);
  r.pod(l.builds);
  const size_t e = l.j.size();
  if (l.offset.empty()) {
    check(e == 0, name);
    return;
  }
  check(static_cast<int>(l.offset.size()) == n + 1 && l.offset[0] == 0 &&
            static_cast<size_t>(l.offset[n]) == e,
        name);
  for (int i = 0; i < n; ++i) check(l.offset[i] <= l.offset[i + 1], name);
  check(l.sx.size() == e && l.sy.size() == e && (l.hist.empty() || l.hist.size() == e), name);
  for (int j : l.j) check(j >= 0 && j < n, name);
  if (!l.rev_offset.empty()) {
    check(static_cast<int>(l.rev_offset.size()) == n + 1 && l.rev_k.size() == e, name);
    for (int k : l.rev_k) check(k >= 0 && static_cast<size_t>(k) < e, name);
    for (int q = 0; q < n; ++q) check(l.rev_offset[q] <= l.rev_offset[q + 1], name);
    check(l.rev_offset[0] == 0 && static_cast<size_t>(l.rev_offset[n]) == e, name);
  }
}

bool multistep(const Model& m) {
  return m.integrator == IntegratorKind::kAbm3 || m.integrator == IntegratorKind::kBeeman;
}

}  // namespace

uint64_t hash_bytes(std::string_view b, uint64_t seed) {
  uint64_t h = mix(seed ^ 0x9e3779b97f4a7c15ULL ^ b.size());
  size_t i = 0;
  for (; i + 8 <= b.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, b.data() + i, 8);
    h = mix(h ^ w) + 0x9e3779b97f4a7c15ULL;
  }
  uint64_t tail = 0;
  std::memcpy(&tail, b.data() + i, b.size() - i);
  return mix(h ^ tail ^ (static_cast<uint64_t>(b.size() - i) << 56));
}

uint64_t model_fingerprint(const Model& m) {
  Writer w;
  w.pod(m.lx), w.pod(m.ly), w.pod(m.liquid_height0);
  w.vec(std::vector<Vec3>{m.gravity});
  w.pod(m.eta), w.pod(m.rho_l), w.pod(m.temperature), w.pod(m.eps_r);
  w.pod(m.n);
  w.vec(m.radius), w.vec(m.mass), w.vec(m.inv_inertia), w.vec(m.drag_coef), w.vec(m.moment);
  w.pod(m.rho_s);
  w.vec(m.x0), w.vec(m.v0);
  w.pod(m.seed);
  const Flags& f = m.on;
  for (bool b : {f.gravity, f.drag, f.magnetic_external, f.double_layer, f.van_der_waals, f.dipole,
                 f.mutual_dipole, f.tangential, f.rotation, f.flow})
    w.pod(static_cast<uint8_t>(b));
  const ContactModel& c = m.contact;
  w.pod(static_cast<uint8_t>(c.hertz_material));
  for (double x : {c.e_star, c.g_star, c.kn_const, c.kt_const, c.f_max, c.lambda0, c.restitution,
                   c.damping_beta, c.mu_static, c.mu_dynamic, c.max_overlap_rel})
    w.pod(x);
  const MagneticModel& g = m.mag;
  w.vec(std::vector<Vec3>{g.dir});
  for (double x : {g.b, g.grad_b, g.h0, g.specific_m, g.specific_m_bound, g.mutual_tol}) w.pod(x);
  w.pod(g.mutual_max_iter);
  w.pod(static_cast<int>(m.flow.kind));
  for (double x : {m.flow.dp, m.flow.r_m, m.flow.u_const, m.flow.k0, m.flow.tortuosity}) w.pod(x);
  w.pod(static_cast<uint8_t>(m.flow.measured_tortuosity));
  for (double x :
       {m.skin, m.near_gap, m.colloid_gap, m.far_gap, m.dipole_cutoff, m.dipole_split,
        m.far_skin_extra, m.dt, m.sample_interval, m.end_time, m.stop_min_rate_fraction, m.f_ref})
    w.pod(x);
  w.pod(m.dipole_far_every);
  w.pod(static_cast<int>(m.integrator));
  for (int k : {m.every_neighbor, m.every_moment, m.every_analysis, m.every_flow}) w.pod(k);
  w.pod(static_cast<uint8_t>(m.stop_surface_meets_cake));
  w.pod(m.max_steps);
  for (const TermUse& t : m.terms) {
    w.buf += t.name;
    w.pod(t.cutoff), w.pod(t.every);
  }
  return hash_bytes(w.buf, 0x6d616766696c74ULL);
}

std::string save_checkpoint(const Model& m, const State& s, const RunProgress& run) {
  Writer w;
  // time, integrator and far-part bookkeeping, diagnostics the loop reads
  w.pod(s.t), w.pod(s.step), w.pod(s.history_steps), w.pod(s.far_step);
  w.pod(s.max_overlap_rel), w.pod(s.kinetic_energy);
  w.pod(s.mutual.iterations), w.pod(s.mutual.residual), w.pod(s.mutual.max_specific),
      w.pod(static_cast<uint8_t>(s.mutual.converged));
  // particles
  for (const auto* v : {&s.x, &s.v, &s.f, &s.omega, &s.torque, &s.wall_hist, &s.top_hist, &s.m})
    w.vec(*v);
  // integrator history (multistep schemes only read it; the exact drag update of velocity
  // Verlet keeps the other forces of the last evaluation in a1)
  const bool ms = multistep(m);
  w.vec(s.a1, ms || m.exact_drag);
  for (const auto* v : {&s.a2, &s.aw1, &s.aw2, &s.v1, &s.v2}) w.vec(*v, ms);
  // neighbour lists as built, the build positions, the spatial order
  write_list(w, s.near);
  write_list(w, s.far);
  w.vec(s.x_at_build), w.vec(s.x_at_far_build), w.vec(s.wrap_sx), w.vec(s.wrap_sy);
  w.vec(s.slot_id);
  w.vec(s.id);  // the storage order (particle_order.h)
  w.vec(s.f_far);
  // flow and cake
  const FlowState& f = s.flow;
  for (double x :
       {f.liquid_height, f.filtrate_volume, f.u, f.u0, f.pressure, f.cake_resistance, f.cake_height,
        f.cake_porosity, f.tortuosity_used, f.cake_top, f.u_drive, f.t_surface_meets_cake,
        f.tortuosity_geometric, f.tortuosity_at_height, f.profile_dz})
    w.pod(x);
  w.pod(f.cake_particles);
  w.pod(static_cast<uint8_t>(f.surface_met_cake));
  w.vec(f.porosity_profile);
  w.vec(s.in_cake), w.vec(s.sauter_profile);
  // the run loop
  w.pod(run.seq), w.pod(run.next_sample), w.pod(run.wall_s);
  w.vec(run.sample_t), w.vec(run.sample_v), w.vec(run.sample_p);
  w.pod(run.snapshot_seq), w.pod(run.next_snapshot), w.pod(run.snapshot_step);

  Writer h;
  h.buf.append(kMagic, 8);
  h.pod(kCheckpointVersion);
  h.pod(model_fingerprint(m));
  h.pod(s.step), h.pod(s.t), h.pod(run.seq);
  h.pod(static_cast<uint64_t>(w.buf.size()));
  h.buf += w.buf;
  h.pod(hash_bytes(h.buf));
  return std::move(h.buf);
}

CheckpointInfo peek_checkpoint(std::string_view b) {
  if (b.size() < kHeaderBytes + 8 || std::memcmp(b.data(), kMagic, 8) != 0)
    throw CheckpointError("not a magfilt checkpoint (" + std::to_string(b.size()) + " bytes)");
  Reader r(b.substr(8));
  CheckpointInfo i;
  i.version = r.pod<uint32_t>();
  i.fingerprint = r.pod<uint64_t>();
  i.step = r.pod<int64_t>();
  i.t = r.pod<double>();
  i.seq = r.pod<int64_t>();
  const uint64_t payload = r.pod<uint64_t>();
  if (payload != b.size() - kHeaderBytes - 8)
    throw CheckpointError("checkpoint length " + std::to_string(b.size()) +
                          " bytes does not match its header");
  i.bytes = b.size();
  return i;
}

void restore_checkpoint(const Model& m, std::string_view b, State& s, RunProgress* run) {
  const CheckpointInfo info = peek_checkpoint(b);
  if (info.version != kCheckpointVersion)
    throw CheckpointError("checkpoint format version " + std::to_string(info.version) +
                          ", this build reads version " + std::to_string(kCheckpointVersion));
  uint64_t sum;
  std::memcpy(&sum, b.data() + b.size() - 8, 8);
  if (sum != hash_bytes(b.substr(0, b.size() - 8)))
    throw CheckpointError("checkpoint checksum mismatch (damaged)");
  if (info.fingerprint != model_fingerprint(m))
    throw CheckpointError(
        "checkpoint belongs to another model (fingerprint differs: the scene "
        "or the code that compiles it changed)");
  const int n = m.n;
  Reader r(b.substr(kHeaderBytes, b.size() - kHeaderBytes - 8));
  r.pod(s.t), r.pod(s.step), r.pod(s.history_steps), r.pod(s.far_step);
  r.pod(s.max_overlap_rel), r.pod(s.kinetic_energy);
  r.pod(s.mutual.iterations), r.pod(s.mutual.residual), r.pod(s.mutual.max_specific);
  s.mutual.converged = r.pod<uint8_t>() != 0;
  r.vec_fixed(s.x, "x"), r.vec_fixed(s.v, "v"), r.vec_fixed(s.f, "f");
  r.vec_fixed(s.omega, "omega"), r.vec_fixed(s.torque, "torque");
  s.torque_set.assign(s.torque.size(), 1);  // any torque may be set; the next reset clears it
  r.vec_fixed(s.wall_hist, "wall_hist"), r.vec_fixed(s.top_hist, "top_hist");
  for (size_t i = 0; i < s.wall_touch.size(); ++i)
    s.wall_touch[i] = (s.wall_hist[i].isZero(0) ? 0 : 1) | (s.top_hist[i].isZero(0) ? 0 : 2);
  r.vec_fixed(s.m, "moments");
  r.vec_fixed(s.a1, "a1"), r.vec_fixed(s.a2, "a2"), r.vec_fixed(s.aw1, "aw1");
  r.vec_fixed(s.aw2, "aw2"), r.vec_fixed(s.v1, "v1"), r.vec_fixed(s.v2, "v2");
  read_list(r, s.near, n, "near list");
  read_list(r, s.far, n, "far list");
  r.vec_any(s.x_at_build, "x_at_build"), r.vec_any(s.x_at_far_build, "x_at_far_build");
  r.vec_any(s.wrap_sx, "wrap_sx"), r.vec_any(s.wrap_sy, "wrap_sy");
  r.vec_any(s.slot_id, "slot_id");
  r.vec_any(s.id, "storage order");
  r.vec_fixed(s.f_far, "f_far");
  FlowState& f = s.flow;
  for (double* x :
       {&f.liquid_height, &f.filtrate_volume, &f.u, &f.u0, &f.pressure, &f.cake_resistance,
        &f.cake_height, &f.cake_porosity, &f.tortuosity_used, &f.cake_top, &f.u_drive,
        &f.t_surface_meets_cake, &f.tortuosity_geometric, &f.tortuosity_at_height, &f.profile_dz})
    r.pod(*x);
  r.pod(f.cake_particles);
  f.surface_met_cake = r.pod<uint8_t>() != 0;
  r.vec_any(f.porosity_profile, "porosity_profile");
  r.vec_any(s.in_cake, "in_cake"), r.vec_any(s.sauter_profile, "sauter_profile");
  RunProgress p;
  r.pod(p.seq), r.pod(p.next_sample), r.pod(p.wall_s);
  r.vec_any(p.sample_t, "samples"), r.vec_any(p.sample_v, "samples"),
      r.vec_any(p.sample_p, "samples");
  r.pod(p.snapshot_seq), r.pod(p.next_snapshot), r.pod(p.snapshot_step);
  if (r.left() != 0) throw CheckpointError("checkpoint has trailing bytes");

  // per-particle arrays of the lists: n entries (or none before the first build)
  auto per_particle = [&](size_t k, const char* what) {
    check(k == 0 || k == static_cast<size_t>(n), what);
  };
  per_particle(s.x_at_build.size(), "x_at_build");
  per_particle(s.x_at_far_build.size(), "x_at_far_build");
  per_particle(s.wrap_sx.size(), "wrap_sx");
  check(s.wrap_sy.size() == s.wrap_sx.size(), "wrap_sy");
  check(static_cast<int>(s.slot_id.size()) == n, "slot_id");
  std::vector<uint8_t> seen(n, 0);
  for (int id : s.slot_id) {
    check(id >= 0 && id < n && !seen[id], "slot_id");
    seen[id] = 1;
  }
  check(static_cast<int>(s.id.size()) == n, "storage order");
  std::fill(seen.begin(), seen.end(), 0);
  for (int id : s.id) {
    check(id >= 0 && id < n && !seen[id], "storage order");
    seen[id] = 1;
  }
  check(s.in_cake.empty() || static_cast<int>(s.in_cake.size()) == n, "in_cake");
  check(s.sauter_profile.size() == f.porosity_profile.size(), "sauter_profile");
  check(p.sample_v.size() == p.sample_t.size() && p.sample_p.size() == p.sample_t.size(),
        "samples");
  check(p.snapshot_seq >= 0 && p.snapshot_step <= s.step, "snapshot progress");

  // the constants in the storage order, and the per-slot constants and scratch
  // build_near_list sets beside the list (near_list.cc)
  apply_storage_order(m, s);
  s.slot_of.resize(n);
  for (int q = 0; q < n; ++q) s.slot_of[s.slot_id[q]] = q;
  if (!s.near.offset.empty()) index_partners(s.near, n, s.cell_next);
  PairScratch& w = s.pair;
  size_slots(m, s);
  if (m.threads > 1) {
    w.ef.resize(s.near.j.size());
    w.ec.resize(s.near.j.size());
  }
  w.own_f.assign(n, Vec3::Zero());
  w.touched.assign(n, 0);
  w.own_t.assign(n, Vec3::Zero());
  w.f.assign(n, Vec3::Zero());
  w.t.assign(n, Vec3::Zero());
  if (m.on.dipole) w.mom.resize(n);
  if (!s.in_cake.empty()) s.z_scratch.assign(n, 0.0);
  if (run) *run = std::move(p);
}

}  // namespace magfilt
