// api.cc: the run loop shared by the daemon's workers and magfilt-sim: validate,
// compile, step to the stop condition, sample, watch for failure, fill the result.
#include "core/api.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "core/filtration/result.h"
#include "core/format.h"
#include "core/model/compile.h"
#include "core/model/time_scales.h"
#include "core/snapshot.h"
#include "core/step/checkpoint.h"
#include "core/step/integrate.h"
#include "core/step/parallel.h"
#include "core/step/particle_order.h"
#include "core/step/step.h"
#include "core/step/thread_choice.h"

namespace magfilt {

namespace {

v1::Sample take_sample(const Model& m, const State& s, int64_t seq) {
  v1::Sample x;
  x.set_seq(seq);
  x.set_t_s(s.t);
  x.set_step(s.step);
  x.set_filtrate_volume_m3(s.flow.filtrate_volume);
  x.set_specific_filtrate_m3_per_m2(s.flow.filtrate_volume / (m.lx * m.ly));
  x.set_cake_height_m(s.flow.cake_height);
  x.set_liquid_height_m(s.flow.liquid_height);
  x.set_filtrate_velocity_m_per_s(s.flow.u);
  x.set_cake_porosity(s.flow.cake_porosity);
  x.set_max_overlap_rel(s.max_overlap_rel);
  x.set_kinetic_energy_j(s.kinetic_energy);
  x.set_pressure_pa(s.flow.pressure);
  x.set_cake_particles(s.flow.cake_particles);
  return x;
}

// the failure checks (a method that fails says so, loudly): NaN/Inf, overlap beyond
// the allowed fraction, speeds far beyond any the scene can produce. detection reads the
// state only; the message (and its allocation) is made once, when something is wrong.
enum class Health { kOk, kNonFinite, kOverlap, kBlowUp, kMomentBound };

Health check_health(const Model& m, const State& s, double v_limit, int& culprit) {
  if (!std::isfinite(s.kinetic_energy)) return Health::kNonFinite;
  if (s.max_overlap_rel > m.contact.max_overlap_rel) return Health::kOverlap;
  // the dipole cut-off and time step hold for moments up to the a-priori bound only
  if (m.on.mutual_dipole && s.mutual.max_specific > m.mag.specific_m_bound * (1 + 1e-9))
    return Health::kMomentBound;
  for (int i = 0; i < m.n; ++i)
    if (s.v[i].squaredNorm() > v_limit * v_limit) {
      culprit = i;
      return Health::kBlowUp;
    }
  return Health::kOk;
}

std::string health_message(Health h, const Model& m, const State& s, double v_limit, int culprit) {
  const std::string where = " at step " + std::to_string(s.step) + " (t = " + sig(s.t, 3) + " s)";
  // a dt above the predicted limit (numerics.allow_unstable) is the likely cause: say so
  const bool over = m.dt > m.dt_stable;
  const std::string hint =
      std::string(over ? "; likely cause: numerical instability, dt = " : "; dt = ") +
      sig(m.dt, 3) + " s is " +
      (over ? "above the predicted stable dt " : "within the predicted stable dt ") +
      sig(m.dt_stable, 3) + " s for " + integrator_name(m.integrator) + " (limited by " +
      m.dt_limited_by + ")";
  switch (h) {
    case Health::kNonFinite:
      return "non-finite state (NaN/Inf)" + where + hint +
             "; lower numerics.dt_s or set it 0 to derive it";
    case Health::kOverlap:
      return "contact overlap " + sig(s.max_overlap_rel, 3) +
             " d exceeds contact.max_overlap_rel " + sig(m.contact.max_overlap_rel, 3) + where +
             hint +
             "; the contacts are too soft for the load (raise contact.f_max_n or "
             "youngs_modulus_pa) or dt is too large";
    case Health::kBlowUp:
      return "energy blow-up: particle " + std::to_string(s.id[culprit]) + " moves at " +
             sig(s.v[culprit].norm(), 3) + " m/s, over 100x the fastest speed the scene drives (" +
             sig(v_limit / 100, 3) + " m/s)" + where + hint + "; lower numerics.dt_s";
    case Health::kMomentBound:
      return "mutual moments reached M = " + sig(s.mutual.max_specific, 4) +
             " A m^2/kg, above the bound " + sig(m.mag.specific_m_bound, 4) +
             " A m^2/kg the dipole cut-off and time step were derived for" + where +
             "; the beads sit closer than a chain along the field allows (docs/physics.md §3.5); "
             "use moment_model FIXED or a lower magnetic.mass_susceptibility_m3_per_kg";
    case Health::kOk:
      break;
  }
  return {};
}

}  // namespace

int job_threads(int requested, const RunOptions& opts) {
  const int cores = opts.cores > 0
                        ? opts.cores
                        : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int share = std::max(1, cores / std::max(1, opts.jobs));
  return std::clamp(requested, 1, share);
}

Checked compile_for_run(const v1::Scene& scene, const RunOptions& opts) {
  // the model's count, clamped as a run's; a count out of range is reported by the field
  // checks
  const int threads = job_threads(scene_threads(scene), opts);
  std::optional<ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  return check_and_compile(scene, pool ? &*pool : nullptr);
}

namespace {
RunOutcome run_impl(const v1::Scene& scene, RunSink& sink, const Model* compiled,
                    const RunOptions& opts);
}  // namespace

RunOutcome run_scene(const v1::Scene& scene, RunSink& sink, const RunOptions& opts) {
  return run_impl(scene, sink, nullptr, opts);
}

RunOutcome run_compiled(const v1::Scene& scene, const Model& m, RunSink& sink,
                        const RunOptions& opts) {
  return run_impl(scene, sink, &m, opts);
}

namespace {

RunOutcome run_impl(const v1::Scene& scene, RunSink& sink, const Model* compiled,
                    const RunOptions& opts) {
  RunOutcome out;
  const auto t_wall0 = std::chrono::steady_clock::now();
  // field checks, then compile once (it reports the physics checks)
  Checked c;
  if (!compiled) {
    c = compile_for_run(scene, opts);
    if (!c.model) {
      out.error = "invalid scene: " + c.errors.front().to_string();
      return out;
    }
    compiled = &*c.model;
  }
  const Model& m = *compiled;
  State s = make_state(m);
  // the threads of this run: the caller's share of the cores (job_threads)
  std::optional<ThreadPool> pool_storage;
  const int threads = job_threads(m.threads, opts);
  if (threads > 1) pool_storage.emplace(threads);
  ThreadPool* pool = pool_storage ? &*pool_storage : nullptr;

  const double v_limit = 100 * impact_speed(m);
  int64_t seq = 0;
  double next_sample = 0;
  double wall_before = 0;  // wall time of the attempts before a resume [s]
  ResultBuilder results(m, filtration::pore_flow_setting(scene));
  // the threads of the current step (the pool, or none while the run steps alone)
  ThreadPool* step_pool = pool;
  auto sample = [&] {
    // without flow nothing in the step needs the cake: analysed when a sample shows it
    if (!m.on.flow) analysis_stage(m, s, step_pool);
    const v1::Sample x = take_sample(m, s, ++seq);
    results.add_sample(x);
    sink.on_sample(x);
    next_sample = s.t + m.sample_interval;
  };
  // particle snapshots on the grid k * output.snapshot_interval_s (core/snapshot.h)
  int64_t snap_seq = 0, snap_step = -1;
  double next_snapshot = next_snapshot_time(m, -m.snapshot_interval);
  auto snapshot = [&] {
    sink.on_snapshot(take_snapshot(m, s, ++snap_seq, false));
    snap_step = s.step;
    while (next_snapshot <= s.t + 1e-3 * m.dt) next_snapshot += m.snapshot_interval;
  };
  // resume: the checkpoint replaces initialize() and the first sample (checkpoint.h)
  bool resumed = false;
  if (!opts.resume.empty()) {
    try {
      RunProgress p;
      restore_checkpoint(m, opts.resume, s, &p);
      seq = p.seq;
      next_sample = p.next_sample;
      wall_before = p.wall_s;
      results.restore(std::move(p.sample_t), std::move(p.sample_v), std::move(p.sample_p));
      snap_seq = p.snapshot_seq;
      snap_step = p.snapshot_step;
      next_snapshot = p.next_snapshot;
      resumed = true;
      out.start_step = s.step;
      sink.on_resumed({s.step, s.t, seq, snap_seq});
    } catch (const CheckpointError& e) {
      s = make_state(m);
      sink.on_resume_rejected(e.what());
    }
  }
  if (!resumed) {
    initialize(m, s, pool);
    sample();
    if (m.snapshot_interval > 0) snapshot();
  }
  auto wall_now = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
  };
  auto checkpoint = [&] {
    RunProgress p;
    p.seq = seq;
    p.next_sample = next_sample;
    p.wall_s = wall_now();
    results.columns(p.sample_t, p.sample_v, p.sample_p);
    p.snapshot_seq = snap_seq;
    p.next_snapshot = next_snapshot;
    p.snapshot_step = snap_step;
    sink.on_checkpoint(save_checkpoint(m, s, p), {s.step, s.t, seq, snap_seq});
  };

  // the pool, or this thread alone, whichever is faster on the machine as it is now
  // (the same bits either way: core/step/thread_choice.h)
  ThreadChoice choice(m.threads_fixed ? nullptr : pool, job_threads(1 << 20, opts));
  auto pool_for_step = [&] {
    if (!pool || m.threads_fixed) return pool;
    const double now =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return choice.next(now);
  };
  std::string stop;
  for (;;) {
    step_pool = pool_for_step();
    step(m, s, step_pool);
    // the kinetic energy feeds the health check and the samples
    // a dt predicted unstable (numerics.allow_unstable) is watched every step: it blows up
    // within a few steps, before the analysis interval would see it
    const bool watch = (s.step % m.every_analysis == 0) || (m.allow_unstable && m.dt > m.dt_stable);
    if (watch || s.t >= next_sample) s.kinetic_energy = kinetic_energy(m, s, step_pool);
    if (watch || s.max_overlap_rel > m.contact.max_overlap_rel) {
      int culprit = -1;
      const Health h = check_health(m, s, v_limit, culprit);
      if (h != Health::kOk) {
        out.error = health_message(h, m, s, v_limit, culprit);
        out.status = RunOutcome::Status::kFailed;
        break;
      }
    }
    if (s.t >= next_sample - 1e-3 * m.dt) sample();
    if (s.t >= next_snapshot - 1e-3 * m.dt) snapshot();
    if (s.t >= m.end_time - 1e-3 * m.dt) {
      stop = "end_time";
      break;
    }
    if (m.max_steps > 0 && s.step >= m.max_steps) {
      stop = "max_steps";
      break;
    }
    // the flow stage stops the surface at the cake top (the medium without cake)
    // (a last cake analysis: every solid the surface has pressed onto the cake is cake)
    if (m.stop_surface_meets_cake && s.flow.surface_met_cake) {
      analysis_stage(m, s, step_pool);
      stop = "surface_meets_cake";
      break;
    }
    if (m.stop_min_rate_fraction > 0 && s.flow.u0 > 0 &&
        s.flow.u < m.stop_min_rate_fraction * s.flow.u0) {
      stop = "min_rate";
      break;
    }
    // a checkpoint between two steps: the state goes on from here exactly as it would
    if (sink.checkpoint_due()) checkpoint();
    // polled every step (an atomic load in the daemon's sink), so a cancel reaches even
    // a large scene whose steps take long within one step
    if (sink.cancel_requested()) {
      out.status = RunOutcome::Status::kCancelled;
      out.error = "cancelled at step " + std::to_string(s.step);
      break;
    }
  }
  if (!stop.empty()) {
    s.kinetic_energy = kinetic_energy(m, s, step_pool);
    if (!m.on.flow) analysis_stage(m, s, step_pool);  // the result's cake is the final state's
    if (seq == 0 || s.t > next_sample - m.sample_interval + 1e-3 * m.dt) sample();
    out.status = RunOutcome::Status::kSucceeded;
  }
  const double wall = wall_now();
  restore_id_order(m, s);  // the outputs read the particles by index = id
  out.result = results.finish(s, stop, wall);
  if (pool && !m.threads_fixed && choice.steps() > 0) {
    auto& mx = *out.result.mutable_metrics();
    mx["threads_pool_step_fraction"] = double(choice.pool_steps()) / double(choice.steps());
    mx["threads_choices"] = choice.choices();
  }
  // the state the run ended with (succeeded or failed; a cancelled run, which a daemon
  // shutdown resumes from its checkpoint, ends without one). Taken at the step of the last
  // periodic snapshot, it replaces that one (same seq, final set).
  if (out.status != RunOutcome::Status::kCancelled) {
    if (snap_step == s.step && snap_seq > 0) --snap_seq;
    sink.on_snapshot(take_snapshot(m, s, ++snap_seq, true));
  }
  out.particles.reserve(m.n);
  for (int i = 0; i < m.n; ++i) {
    v1::Particle& p = out.particles.emplace_back();
    p.set_id(i);
    p.set_diameter_m(2 * m.radius[i]);
    p.set_x_m(s.x[i].x());
    p.set_y_m(s.x[i].y());
    p.set_z_m(s.x[i].z());
    p.set_vx_m_per_s(s.v[i].x());
    p.set_vy_m_per_s(s.v[i].y());
    p.set_vz_m_per_s(s.v[i].z());
  }
  return out;
}

}  // namespace

}  // namespace magfilt
