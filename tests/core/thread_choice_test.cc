// thread_choice_test.cc: a run's thread count chosen by measurement (core/step/
// thread_choice.h). the choice follows the faster option, re-probes when the machine
// changes, and switching between the pool and one thread at any step leaves every bit of
// the state unchanged.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/step/parallel.h"
#include "core/step/step.h"
#include "core/step/thread_choice.h"

namespace magfilt {
namespace {

// a run of 1 ms steps on a 2-core machine, the pool (2 threads) used when the other
// runnable threads leave a core per thread: others(t) is the machine; returns the fraction
// of steps on the pool in [t_from, t_end)
template <class Others>
double pool_fraction(ThreadPool& pool, Others&& others, double t_from, double t_end,
                     int* choices = nullptr) {
  double t = 0;
  ThreadChoice c(&pool, 2, [&] { return others(t); });
  int64_t on = 0, counted = 0;
  for (; t < t_end; t += 1e-3) {
    const bool p = c.next(t) == &pool;
    if (t >= t_from) ++counted, on += p;
  }
  if (choices) *choices = c.choices();
  return double(on) / double(counted);
}

TEST(ThreadChoice, UsesThePoolWhileTheMachineHasACorePerThread) {
  ThreadPool pool(2);
  int choices = 0;
  // idle machine: the pool, apart from the probe steps (9 of every 1-8 s)
  EXPECT_GT(pool_fraction(
                pool, [](double) { return 0; }, 0, 60, &choices),
            0.99);
  EXPECT_GT(choices, 7);
  // one other busy process: one thread
  EXPECT_EQ(pool_fraction(
                pool, [](double) { return 1; }, 0, 60),
            0.0);
  // a compiler that is runnable now and then (1 in 4 samples): the median sees the idle core
  int k = 0;
  EXPECT_GT(pool_fraction(
                pool, [&](double) { return (k++ % 4) == 0; }, 0, 60),
            0.99);
  // the machine gets busy at t = 20 s: within one keep window (at most 8 s) the run is
  // on one thread; it is idle again at 50 s: back on the pool within 0.3 s (on one
  // thread the run probes every 0.25 s)
  auto busy = [](double t) { return t >= 20 && t < 50 ? 1 : 0; };
  EXPECT_EQ(pool_fraction(pool, busy, 28, 50), 0.0);
  EXPECT_GT(pool_fraction(pool, busy, 50.3, 60), 0.99);
  // unknown (no /proc): the pool, as numerics.threads asks
  EXPECT_GT(pool_fraction(
                pool, [](double) { return -1; }, 0, 10),
            0.99);
  // without a pool there is nothing to choose
  ThreadChoice none(nullptr, 2);
  EXPECT_EQ(none.next(0), nullptr);
  // this machine's count is readable and sane
  const int others = other_runnable_threads();
  EXPECT_GE(others, 0);
}

// 200 dry frictional 1 mm beads with rotation poured into a 5 x 5 d box
v1::Scene pour() {
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(
                  R"({"domain": {"lx_m": 0.005, "ly_m": 0.005},
    "fluid": {"viscosity_pa_s": 1.8e-5, "density_kg_m3": 1.2, "no_drag": true},
    "particles": {"density_kg_m3": 2500, "diameter_m": 0.001, "count": 200,
                  "solids_volume_fraction": 0.3, "seed": 11},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 0.002, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.3, "rotation": true},
    "process": {"mode": "NO_FLOW"}, "numerics": {"threads": 2},
    "stop": {"end_time_s": 1}})",
                  &sc)
                  .ok());
  return sc;
}

uint64_t hash(const State& s) {
  uint64_t h = 1469598103934665603ULL;
  for (const auto* a : {&s.x, &s.v, &s.omega}) {
    const auto* p = reinterpret_cast<const unsigned char*>(a->data());
    for (size_t k = 0; k < a->size() * sizeof(Vec3); ++k) h = (h ^ p[k]) * 1099511628211ULL;
  }
  return h;
}

TEST(ThreadChoice, SwitchingBetweenPoolAndOneThreadLeavesTheBitsUnchanged) {
  const Model m = compile(pour());
  ThreadPool pool(2);
  State alone = make_state(m), mixed = make_state(m);
  initialize(m, alone, nullptr);
  initialize(m, mixed, &pool);
  for (int k = 0; k < 2500; ++k) {
    step(m, alone, nullptr);
    step(m, mixed, (k / 7) % 2 ? &pool : nullptr);  // switch every 7 steps
  }
  EXPECT_GT(pool.last_parts(), 1);
  EXPECT_EQ(hash(mixed), hash(alone));
}

}  // namespace
}  // namespace magfilt
