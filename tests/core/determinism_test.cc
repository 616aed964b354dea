// determinism_test.cc: a run is a function of the scene alone (scene.proto: "same seed,
// same scene: bit-identical run"; numerics.threads: "results are bit-identical for any
// count"). hashes the final positions and velocities, bitwise, of a frictional settling
// scene for 1, 2 and 3 threads and two runs with the same seed; another seed differs. the
// pair sums are the same bits for any partition of the near list's rows into blocks.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <tuple>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/step/pair_loop.h"
#include "core/step/parallel.h"
#include "core/step/step.h"

namespace magfilt {
namespace {

// 200 dry frictional 1 mm beads with rotation poured into a 5 x 5 d box (the physics of
// scenes/settling-bed.json, fewer particles)
v1::Scene settling_scene(int threads, uint64_t seed) {
  const std::string json = R"({"domain": {"lx_m": 0.005, "ly_m": 0.005},
    "fluid": {"viscosity_pa_s": 1.8e-5, "density_kg_m3": 1.2, "no_drag": true},
    "particles": {"density_kg_m3": 2500, "diameter_m": 0.001, "count": 200,
                  "solids_volume_fraction": 0.3, "seed": )" +
                           std::to_string(seed) + R"(},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 0.002, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.3, "rotation": true},
    "process": {"mode": "NO_FLOW"}, "numerics": {"threads": )" +
                           std::to_string(threads) + R"(},
    "stop": {"end_time_s": 1}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return sc;
}

// fnv-1a over the bytes of x and v
uint64_t hash_state(const State& s) {
  uint64_t h = 1469598103934665603ULL;
  auto add = [&](const std::vector<Vec3>& a) {
    const auto* p = reinterpret_cast<const unsigned char*>(a.data());
    for (size_t k = 0; k < a.size() * sizeof(Vec3); ++k) h = (h ^ p[k]) * 1099511628211ULL;
  };
  add(s.x);
  add(s.v);
  return h;
}

struct Outcome {
  uint64_t hash;
  int parts;
  int contacts;
  double energy;  // the kinetic energy summed on the run's threads
};

// runs the model `steps` steps on `threads` threads (the caller owns them, step.h), calls
// each(state) after every step, and returns what f makes of the final state and the pool
// (nullptr on one thread)
template <class Each, class F>
auto run_steps(const Model& m, int threads, int steps, Each&& each, F&& f) {
  State s = make_state(m);
  std::optional<ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  ThreadPool* p = pool ? &*pool : nullptr;
  initialize(m, s, p);
  for (int k = 0; k < steps; ++k) {
    step(m, s, p);
    each(s);
  }
  return f(s, p);
}

Outcome run(int threads, uint64_t seed) {
  const Model m = compile(settling_scene(threads, seed));
  // 2500 steps = 0.029 s: the pour is under way, beads collide with each other and the wall
  return run_steps(
      m, threads, 2500, [](const State&) {},
      [&](State& s, ThreadPool* p) {
        int contacts = 0;
        for (int k = 0; k < s.near.size(); ++k) contacts += !s.near.hist[k].isZero(0.0);
        const int parts = p ? p->last_parts() : 1;
        return Outcome{hash_state(s), parts, contacts, kinetic_energy(m, s, p)};
      });
}

TEST(Determinism, BitIdenticalForAnyThreadCountAndSameSeed) {
  const Outcome one = run(1, 7), two = run(2, 7), three = run(3, 7), again = run(1, 7);
  // the threaded runs really split the loops (200 particles >= kMinItemsPerThread per part)
  EXPECT_EQ(one.parts, 1);
  EXPECT_EQ(two.parts, 2);
  EXPECT_EQ(three.parts, 3);
  // frictional contacts with tangential history exist at the end (the hard case; the
  // half list holds each contact once)
  EXPECT_GT(one.contacts, 25);
  EXPECT_EQ(two.hash, one.hash);
  EXPECT_EQ(three.hash, one.hash);
  EXPECT_EQ(again.hash, one.hash);
  // the kinetic energy's terms computed by chunks on the threads, summed in id order
  EXPECT_GT(one.energy, 0.0);
  EXPECT_EQ(std::memcmp(&two.energy, &one.energy, sizeof(double)), 0) << two.energy - one.energy;
  EXPECT_EQ(std::memcmp(&three.energy, &one.energy, sizeof(double)), 0)
      << three.energy - one.energy;
  // another seed: other sizes/positions, another state (the hash sees the state)
  EXPECT_NE(run(1, 8).hash, one.hash);
}

// the threaded step in one job (each row block passes its own particles just ahead of its
// rows, force_stage.cc): 2000 beads stored in cell order in a 16 x 16 d box, so that each
// of two to four blocks holds more than the list's reach (and the last one also the slots
// reached across the periodic side). more threads than cores also make late blocks, whose
// heads the block before passes
TEST(Determinism, SweptBlocksGiveTheBitsOfOneThread) {
  auto run_swept = [](int threads, int64_t* swept) {
    v1::Scene sc = settling_scene(threads, 3);
    sc.mutable_domain()->set_lx_m(0.016);
    sc.mutable_domain()->set_ly_m(0.016);
    sc.mutable_particles()->set_count(2000);
    sc.mutable_numerics()->set_particle_storage(v1::STORAGE_SPATIAL);
    const Model m = compile(sc);
    // the largest overlap of every force call (its per-block slots read before the skin
    // criterion's pass reuses them), hashed over the run
    uint64_t overlaps = 1469598103934665603ULL;
    auto each = [&](const State& s) {
      uint64_t bits;
      std::memcpy(&bits, &s.max_overlap_rel, sizeof bits);
      overlaps = (overlaps ^ bits) * 1099511628211ULL;
    };
    return run_steps(m, threads, 1500, each, [&](State& s, ThreadPool* p) {
      *swept = s.swept_block_steps;
      return std::tuple{hash_state(s), kinetic_energy(m, s, p), overlaps};
    });
  };
  int64_t swept = 0;
  const auto one = run_swept(1, &swept);
  EXPECT_EQ(swept, 0);
  for (const int threads : {2, 3, 4}) {
    const auto many = run_swept(threads, &swept);
    EXPECT_EQ(std::get<0>(many), std::get<0>(one)) << threads << " threads";
    EXPECT_EQ(std::get<1>(many), std::get<1>(one)) << threads << " threads";
    EXPECT_EQ(std::get<2>(many), std::get<2>(one)) << threads << " threads";
    // on 2 threads most steps ran in one job (1400 of 1500 on an idle machine). 3 and 4
    // threads on 2 cores: the split shrinks the blocks of the threads that wait for a core,
    // and the step falls back to the first pass in chunks; the bits stay the same
    if (threads == 2) EXPECT_GT(swept, 100) << threads << " threads";
  }
}

TEST(Determinism, PoolPartitionIsStaticAndCoversTheRange) {
  ThreadPool pool(3);
  std::vector<int> owner(1000, -1);
  auto mark = [&](int part, int b, int e) {
    for (int i = b; i < e; ++i) owner[i] = owner[i] == -1 ? part : -2;
  };
  pool.for_ranges(1000, mark);
  EXPECT_EQ(pool.last_parts(), 3);
  // every index exactly once, contiguous ranges p n / P .. (p + 1) n / P
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(owner[i], i >= 666 ? 2 : i >= 333 ? 1 : 0) << i;
  // small n falls back to the calling thread alone
  std::fill(owner.begin(), owner.end(), -1);
  pool.for_ranges(100, mark);
  EXPECT_EQ(pool.last_parts(), 1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(owner[i], 0);
  // many calls in a row (the per-step use): no lost wake-up, no deadlock
  long sum = 0;
  std::vector<long> part_sum(3, 0);
  auto add = [&](int part, int b, int e) {
    for (int i = b; i < e; ++i) part_sum[part] += i;
  };
  for (int k = 0; k < 2000; ++k) pool.for_ranges(300, add);
  for (long v : part_sum) sum += v;
  EXPECT_EQ(sum, 2000L * (299L * 300 / 2));
}

// the pair forces and torques of the near list (Hertz-Mindlin with springs, rotation)
// evaluated without committing the springs: over all rows at once, and over the rows
// cut into blocks of `block` slots, each block's sums completed by pair_rows and the
// slots reached from an earlier block by reduce_pairs afterwards. returns f and torque;
// *gathered counts the slots reduce_pairs summed.
std::vector<Vec3> pair_sums(const Model& m, State& s, int block, int* gathered) {
  const int n = m.n;
  for (int i = 0; i < n; ++i) s.f[i] = s.torque[i] = Vec3::Zero();
  gather_slots(m, s, 0, n);
  double ov = 0;
  for (int b = 0; b < n; b += block) pair_rows(m, s, m.dt, false, b, std::min(n, b + block), ov);
  *gathered = 0;
  for (int b = 0; b < n; b += block) {
    // in two parts, as two threads share a block's sums (force_stage.cc)
    const int e = std::min(n, b + block), mid = b + (e - b) / 3;
    reduce_pairs(m, s, b, mid, e);
    reduce_pairs(m, s, b, b, mid);
    for (int q = b; q < e; ++q) *gathered += s.near.first_row[q] < b;
  }
  std::vector<Vec3> out(s.f.begin(), s.f.end());
  out.insert(out.end(), s.torque.begin(), s.torque.end());
  return out;
}

TEST(Determinism, PairSumsIdenticalForAnyPartitionOfTheRows) {
  const Model m = compile(settling_scene(3, 7));
  State s = make_state(m);
  initialize(m, s, nullptr);
  for (int k = 0; k < 2500; ++k) step(m, s, nullptr);  // beads in contact, springs loaded
  // the per-entry results a threaded run keeps (sized as for numerics.threads > 1)
  ASSERT_EQ(s.pair.ef.size(), s.near.j.size());
  int gathered = -1;
  const std::vector<Vec3> one = pair_sums(m, s, m.n, &gathered);
  EXPECT_EQ(gathered, 0);  // one block completes every sum itself
  int nonzero = 0;
  for (const Vec3& f : one) nonzero += !f.isZero(0.0);
  EXPECT_GT(nonzero, m.n / 2);
  for (int block : {1, 7, 37, 64, 100, 150}) {
    const std::vector<Vec3> cut = pair_sums(m, s, block, &gathered);
    EXPECT_GT(gathered, 0) << block;  // slots reached from an earlier block exist
    ASSERT_EQ(cut.size(), one.size());
    EXPECT_EQ(std::memcmp(cut.data(), one.data(), one.size() * sizeof(Vec3)), 0) << block;
  }
}

TEST(Determinism, BalancedSplitMovesTowardEqualTimesOfItsParts) {
  // 1000 items; the first 300 cost 3 units each, the rest 1 (a dense bed under a dilute
  // suspension), 1600 in all: equal times put the boundary where 3 b = 800, b = 266.7
  auto cost = [](int b, int e) {
    double t = 0;
    for (int i = b; i < e; ++i) t += i < 300 ? 3.0 : 1.0;
    return t;
  };
  BalancedSplit split;
  split.prepare(1000, 2);
  EXPECT_EQ(split.begin(0), 0);
  EXPECT_EQ(split.begin(1), 500);
  EXPECT_EQ(split.end(1), 1000);
  int last = split.begin(1);
  for (int call = 0; call < 20; ++call) {
    for (int p = 0; p < 2; ++p) split.record(p, cost(split.begin(p), split.end(p)));
    split.rebalance();
    EXPECT_LE(split.begin(1), last) << call;  // toward the balance, never past it
    EXPECT_GE(split.begin(1), 266) << call;
    last = split.begin(1);
  }
  EXPECT_NEAR(split.begin(1), 267, 2);
  // the same count again keeps the boundaries; another count starts from equal shares of
  // the weights (prefix sums): the first 10 items hold all the weight
  split.prepare(1000, 2);
  EXPECT_NEAR(split.begin(1), 267, 2);
  std::vector<int> w(101, 100);
  for (int i = 0; i <= 10; ++i) w[i] = 10 * i;
  split.prepare(100, 2, w.data());
  EXPECT_EQ(split.begin(1), 5);
}

}  // namespace
}  // namespace magfilt
