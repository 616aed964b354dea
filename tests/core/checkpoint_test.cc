// checkpoint_test.cc: a run restored from a checkpoint goes on bit-identically
// (core/checkpoint.h). N steps straight against k steps, checkpoint, restore into a fresh
// State, N - k steps: the final states hash the same, bitwise, for a frictional contact
// scene with rotation, a magnetic ABM3 scene with the far dipole part held over several
// steps (mutual moments), and a cake filtration under constant pressure (also with the
// exact drag update); with 1 and 2
// threads, and with a checkpoint from 1 thread restored on 2. The run loop resumed from a
// checkpoint gives the same samples, result and particles as one that never stopped; a
// checkpoint of another model, another version or with a flipped bit is rejected.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/step/checkpoint.h"
#include "core/step/parallel.h"
#include "core/step/step.h"

namespace magfilt {
namespace {

v1::Scene parse(const std::string& json) {
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

// 200 dry frictional 1 mm beads with rotation poured into a 5 x 5 d box
v1::Scene contact_scene(int threads) {
  return parse(R"({"domain": {"lx_m": 0.005, "ly_m": 0.005},
    "fluid": {"viscosity_pa_s": 1.8e-5, "density_kg_m3": 1.2, "no_drag": true},
    "particles": {"density_kg_m3": 2500, "diameter_m": 0.001, "count": 200,
                  "solids_volume_fraction": 0.3, "seed": 7},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 0.002, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.3, "rotation": true},
    "process": {"mode": "NO_FLOW"}, "numerics": {"threads": )" +
               std::to_string(threads) + R"(}, "stop": {"end_time_s": 1}})");
}

// 120 magnetic beads (chain formation) settling in a 0.1 T field, ABM3, mutual moments,
// the far dipole part evaluated every 7 steps and held between
v1::Scene magnetic_scene(int threads) {
  return parse(R"({"domain": {"lx_m": 5e-5, "ly_m": 5e-5, "liquid_height_m": 6e-5},
    "particles": {"density_kg_m3": 1500, "diameter_m": 5e-6, "count": 120, "seed": 3},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "restitution": 0.5},
    "magnetic": {"b_t": 0.1, "dir_z": 1, "law": "LANGEVIN", "moment_model": "MUTUAL",
                 "mass_susceptibility_m3_per_kg": 1e-4, "saturation_a_m2_per_kg": 20},
    "process": {"mode": "NO_FLOW"},
    "numerics": {"integrator": "ABM3", "dipole_far_every": 7, "threads": )" +
               std::to_string(threads) + R"(}, "stop": {"end_time_s": 1}})");
}

// the e2e cake filtration: 150 beads at 10 kPa, liquid surface falling onto the cake
v1::Scene filtration_scene(int threads) {
  return parse(R"({"domain": {"lx_m": 6e-5, "ly_m": 6e-5, "liquid_height_m": 4e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 150, "seed": 42},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "lambda0_rel": 0.01, "restitution": 0.5},
    "process": {"mode": "CONSTANT_PRESSURE", "pressure_pa": 1e4, "medium_resistance_per_m": 1e10},
    "numerics": {"sample_interval_s": 0.01, "threads": )" +
               std::to_string(threads) +
               R"(}, "stop": {"end_time_s": 0.3, "when_surface_meets_cake": true}})");
}

// the same filtration with the drag integrated exactly over the step: the other forces of
// the last evaluation are integrator state (docs/physics.md §5.4)
v1::Scene exact_drag_filtration_scene(int threads) {
  v1::Scene sc = filtration_scene(threads);
  sc.mutable_numerics()->set_drag_update(v1::EXACT);
  return sc;
}

// the bytes of everything a step reads or writes that is not scratch: the checkpoint
// itself, plus the forces and positions hashed on their own
uint64_t state_hash(const Model& m, const State& s) {
  uint64_t h = hash_bytes(save_checkpoint(m, s));
  auto add = [&](const std::vector<Vec3>& a) {
    h = hash_bytes(
        std::string_view(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(Vec3)), h);
  };
  add(s.x), add(s.v), add(s.f), add(s.omega), add(s.m), add(s.f_far);
  return h;
}

struct Pool {
  explicit Pool(int threads) {
    if (threads > 1) pool.emplace(threads);
  }
  ThreadPool* get() { return pool ? &*pool : nullptr; }
  std::optional<ThreadPool> pool;
};

struct Straight {
  uint64_t hash;
  int near_builds, far_builds;
};

Straight run_straight(const Model& m, int threads, int steps) {
  Pool p(threads);
  State s = make_state(m);
  initialize(m, s, p.get());
  for (int k = 0; k < steps; ++k) step(m, s, p.get());
  return {state_hash(m, s), s.near.builds, s.far.builds};
}

// k steps on `threads_a`, checkpoint, a fresh state restored on `threads_b`, the rest
uint64_t run_split(const Model& m, int threads_a, int threads_b, int k, int steps,
                   size_t* bytes = nullptr) {
  std::string ck;
  {
    Pool p(threads_a);
    State s = make_state(m);
    initialize(m, s, p.get());
    for (int i = 0; i < k; ++i) step(m, s, p.get());
    ck = save_checkpoint(m, s);
  }
  if (bytes) *bytes = ck.size();
  Pool p(threads_b);
  State s = make_state(m);
  restore_checkpoint(m, ck, s);
  EXPECT_EQ(s.step, k);
  for (int i = k; i < steps; ++i) step(m, s, p.get());
  return state_hash(m, s);
}

void expect_resume_identical(v1::Scene (*scene)(int), int steps, const std::vector<int>& splits,
                             const char* what) {
  for (int threads : {1, 2}) {
    const Model m = compile(scene(threads));
    const Straight ref = run_straight(m, threads, steps);
    // the lists were rebuilt during the run: the restore carries them over a rebuild
    EXPECT_GT(ref.near_builds, 2) << what;
    for (int k : splits) {
      EXPECT_EQ(run_split(m, threads, threads, k, steps), ref.hash)
          << what << ": " << threads << " threads, checkpoint at step " << k << " of " << steps;
    }
    // a checkpoint taken on one thread count goes on on another
    EXPECT_EQ(run_split(m, threads, 3 - threads, splits.front(), steps), ref.hash)
        << what << ": checkpoint on " << threads << " threads, resumed on " << 3 - threads;
  }
}

TEST(Checkpoint, ContactSceneResumesBitIdentically) {
  const Model m = compile(contact_scene(1));
  ASSERT_TRUE(m.on.tangential && m.on.rotation);
  expect_resume_identical(contact_scene, 2500, {1, 1237, 2000}, "frictional contacts");
}

TEST(Checkpoint, MagneticAbm3WithHeldFarDipoleResumesBitIdentically) {
  const Model m = compile(magnetic_scene(1));
  ASSERT_EQ(m.integrator, IntegratorKind::kAbm3);
  ASSERT_TRUE(m.on.dipole && m.on.mutual_dipole);
  ASSERT_EQ(m.dipole_far_every, 7);
  ASSERT_GT(m.dipole_split, 0);
  // step 2 is inside the ABM start-up; 303 and 451 lie inside held far intervals
  expect_resume_identical(magnetic_scene, 500, {2, 303, 451}, "magnetic ABM3");
}

TEST(Checkpoint, FiltrationResumesBitIdentically) {
  const Model m = compile(filtration_scene(1));
  ASSERT_TRUE(m.on.flow);
  const int steps = static_cast<int>(0.12 / m.dt);
  expect_resume_identical(filtration_scene, steps, {steps / 3 + 1, 2 * steps / 3 + 3},
                          "filtration");
}

TEST(Checkpoint, FiltrationWithExactDragResumesBitIdentically) {
  const Model m = compile(exact_drag_filtration_scene(1));
  ASSERT_TRUE(m.on.flow && m.exact_drag);
  const int steps = static_cast<int>(0.12 / m.dt);
  // the flow is updated every m.every_flow steps: a split inside an interval and one just
  // after an update
  expect_resume_identical(exact_drag_filtration_scene, steps,
                          {steps / 3 + 1, (steps / 2 / m.every_flow) * m.every_flow + 1},
                          "filtration, exact drag");
}

// the run loop: a sink that asks for one checkpoint after `at` samples, keeps it and then
// cancels; the run resumed from it must give what the straight run gives.
struct Recorder : RunSink {
  int64_t checkpoint_after = -1;  // samples
  bool stop_after_checkpoint = false;
  std::vector<v1::Sample> samples;
  std::string checkpoint;
  CheckpointMark mark, resumed;
  std::string rejected;
  void on_sample(const v1::Sample& s) override { samples.push_back(s); }
  bool checkpoint_due() override {
    return checkpoint.empty() && checkpoint_after >= 0 &&
           static_cast<int64_t>(samples.size()) >= checkpoint_after;
  }
  void on_checkpoint(std::string&& b, const CheckpointMark& m) override {
    checkpoint = std::move(b);
    mark = m;
  }
  bool cancel_requested() const override { return stop_after_checkpoint && !checkpoint.empty(); }
  void on_resumed(const CheckpointMark& m) override { resumed = m; }
  void on_resume_rejected(const std::string& why) override { rejected = why; }
};

void expect_same_outcome(const RunOutcome& a, const RunOutcome& b) {
  ASSERT_EQ(a.status, RunOutcome::Status::kSucceeded) << a.error;
  ASSERT_EQ(b.status, RunOutcome::Status::kSucceeded) << b.error;
  v1::Result ra = a.result, rb = b.result;
  // the wall-clock figures are the only ones that may differ
  for (v1::Result* r : {&ra, &rb}) r->clear_wall_time_s(), r->clear_particle_steps_per_s();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(ra, rb))
      << ra.DebugString() << "\nvs\n"
      << rb.DebugString();
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (size_t i = 0; i < a.particles.size(); ++i)
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(a.particles[i], b.particles[i]))
        << i;
}

TEST(Checkpoint, RunResumedFromCheckpointGivesTheSameSamplesResultAndParticles) {
  const v1::Scene sc = filtration_scene(1);
  Recorder straight;
  const RunOutcome ref = run_scene(sc, straight);
  ASSERT_GT(straight.samples.size(), 10u);

  Recorder first;
  first.checkpoint_after = 7;
  first.stop_after_checkpoint = true;
  const RunOutcome cut = run_scene(sc, first);
  ASSERT_EQ(cut.status, RunOutcome::Status::kCancelled);
  ASSERT_FALSE(first.checkpoint.empty());
  EXPECT_EQ(first.mark.seq, 7);
  EXPECT_GT(first.mark.step, 0);

  Recorder second;
  RunOptions opts;
  opts.resume = first.checkpoint;
  const RunOutcome resumed = run_scene(sc, second, opts);
  EXPECT_TRUE(second.rejected.empty()) << second.rejected;
  EXPECT_EQ(second.resumed.step, first.mark.step);
  EXPECT_EQ(resumed.start_step, first.mark.step);
  expect_same_outcome(ref, resumed);
  // samples: 1..7 from the first attempt, 8.. from the resumed one, equal to the straight run
  std::vector<v1::Sample> joined(first.samples.begin(), first.samples.begin() + 7);
  joined.insert(joined.end(), second.samples.begin(), second.samples.end());
  ASSERT_EQ(joined.size(), straight.samples.size());
  for (size_t i = 0; i < joined.size(); ++i)
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(joined[i], straight.samples[i]))
        << "sample " << i + 1 << ": " << joined[i].DebugString() << " vs "
        << straight.samples[i].DebugString();
}

TEST(Checkpoint, RejectsAnotherModelVersionOrDamage) {
  const Model m = compile(filtration_scene(1));
  State s = make_state(m);
  initialize(m, s);
  for (int i = 0; i < 50; ++i) step(m, s);
  const std::string ck = save_checkpoint(m, s);
  EXPECT_EQ(peek_checkpoint(ck).step, 50);
  {
    State fresh = make_state(m);
    EXPECT_NO_THROW(restore_checkpoint(m, ck, fresh));
  }
  auto rejects = [&](const Model& mm, const std::string& bytes, const std::string& says) {
    State fresh = make_state(mm);
    try {
      restore_checkpoint(mm, bytes, fresh);
      ADD_FAILURE() << "accepted; expected: " << says;
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  v1::Scene other = filtration_scene(1);
  other.mutable_particles()->set_seed(43);
  rejects(compile(other), ck, "another model");
  std::string flipped = ck;
  flipped[flipped.size() / 2] ^= 0x10;
  rejects(m, flipped, "checksum");
  std::string version = ck;
  version[8] = 9;  // format version (after the magic)
  rejects(m, version, "format version 9");
  rejects(m, ck.substr(0, ck.size() - 3), "length");
  rejects(m, "not a checkpoint", "not a magfilt checkpoint");
  // the run loop falls back to t = 0 and says why
  Recorder r;
  RunOptions opts;
  opts.resume = flipped;
  const RunOutcome out = run_scene(filtration_scene(1), r, opts);
  EXPECT_NE(r.rejected.find("checksum"), std::string::npos) << r.rejected;
  EXPECT_EQ(out.start_step, 0);
  EXPECT_EQ(r.samples.front().seq(), 1);
}

// the size of a checkpoint per particle (docs/operations.md quotes it)
TEST(Checkpoint, BytesPerParticle) {
  for (auto* scene : {contact_scene, magnetic_scene, filtration_scene}) {
    const Model m = compile(scene(1));
    size_t bytes = 0;
    run_split(m, 1, 1, 300, 301, &bytes);
    std::printf("checkpoint: %d particles, %zu bytes, %.0f bytes/particle\n", m.n, bytes,
                static_cast<double>(bytes) / m.n);
    EXPECT_GT(bytes, static_cast<size_t>(m.n) * 72);  // x, v, f at least
  }
}

}  // namespace
}  // namespace magfilt
