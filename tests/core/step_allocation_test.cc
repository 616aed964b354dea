// a step never allocates (as in MuJoCo): after the state is sized and the lists
// have been built a few times, step() runs with every heap allocation counted, for a
// scene with every stage on (friction, rotation, DLVO, mutual dipoles, flow, cake
// analysis). the counter replaces the global operator new for this test binary only.
#include <atomic>
#include <cstdlib>
#include <new>
#include <optional>

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "core/model/compile.h"
#include "core/step/parallel.h"
#include "core/step/step.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (std::getenv("MAGFILT_ABORT_ON_ALLOC")) std::abort();
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace magfilt {
namespace {

void expect_no_allocation_in_steps(int threads) {
  v1::Scene sc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(R"({
    "domain": {"lx_m": 2e-5, "ly_m": 2e-5, "liquid_height_m": 6e-5},
    "particles": {"density_kg_m3": 1500, "diameter_m": 2e-6, "count": 200, "seed": 3},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "restitution": 0.5,
                "friction_static": 0.4, "friction_dynamic": 0.3, "rotation": true},
    "dlvo": {"hamaker_j": 1e-20, "ion_concentration_mol_m3": 10, "surface_potential_v": -0.03},
    "magnetic": {"b_t": 0.05, "law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 5e-4,
                 "saturation_a_m2_per_kg": 30, "moment_model": "MUTUAL"},
    "process": {"pressure_pa": 1e5, "medium_resistance_per_m": 1e10},
    "numerics": {"analysis_every": 5, "flow_update_every": 3, "moment_update_every": 4},
    "stop": {"end_time_s": 1}})",
                                                          &sc)
                  .ok());
  sc.mutable_numerics()->set_threads(threads);
  const Model m = compile(sc);
  ASSERT_TRUE(m.on.dipole && m.on.mutual_dipole && m.on.tangential && m.on.rotation &&
              m.on.double_layer && m.on.van_der_waals && m.on.flow);
  State s = make_state(m);
  // the caller's pool (made before counting: a pool allocates only when it is made)
  std::optional<ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  ThreadPool* p = pool ? &*pool : nullptr;
  initialize(m, s, p);
  // warm-up: lists rebuilt and scratch grown to their working size
  for (int k = 0; k < 3000; ++k) step(m, s, p);
  const int builds0 = s.near.builds;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 2000; ++k) step(m, s, p);
  g_counting = false;
  // the window must have exercised the rebuild path, or the test proves little
  EXPECT_GT(s.near.builds, builds0);
  EXPECT_EQ(g_allocations.load(), 0)
      << "heap allocations in 2000 steps on " << threads << " thread(s)";
  // and the threaded loop really ran in parts
  if (p) EXPECT_EQ(p->last_parts(), threads);
}

TEST(StepSequence, AStepNeverAllocates) { expect_no_allocation_in_steps(1); }

TEST(StepSequence, AStepNeverAllocatesOnTwoThreads) { expect_no_allocation_in_steps(2); }

}  // namespace
}  // namespace magfilt
