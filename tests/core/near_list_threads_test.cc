// near_list_threads_test.cc: a near-list build on the pool (the cell sort, the slots, the
// spring carry-over by lower id and the partner index, filled through shared counters by
// whichever thread runs a chunk) gives the same list, bit for bit, as one thread: the
// spatial order, the entries, the carried springs and the partner index with its first
// rows. a frictional settling bed with loaded springs, rebuilt many
// times over (each build a new interleaving of the threads), in both storage orders; the
// skin criterion as the force stage takes it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <google/protobuf/util/json_util.h>

#include "core/model/compile.h"
#include "core/step/neighbor.h"
#include "core/step/parallel.h"
#include "core/step/step.h"

namespace magfilt {
namespace {

// 3000 dry frictional 1 mm beads with rotation poured into a 14 x 14 d box (the physics of
// scenes/settling-bed.json)
Model settling_model(int threads, const std::string& storage) {
  const std::string json = R"({"domain": {"lx_m": 0.014, "ly_m": 0.014},
    "fluid": {"viscosity_pa_s": 1.8e-5, "density_kg_m3": 1.2, "no_drag": true},
    "particles": {"density_kg_m3": 2500, "diameter_m": 0.001, "count": 3000,
                  "solids_volume_fraction": 0.3, "seed": 3},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "f_max_n": 0.002, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.3, "rotation": true},
    "process": {"mode": "NO_FLOW"},
    "numerics": {"threads": )" +
                           std::to_string(threads) +
                           R"(, "threads_fixed": true, "particle_storage": ")" + storage +
                           R"("}, "stop": {"end_time_s": 1}})";
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  return compile(sc);
}

template <class T>
std::vector<unsigned char> bytes(const std::vector<T>& v) {
  std::vector<unsigned char> b(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}

// everything a build writes that a later step or build reads
struct Built {
  std::vector<std::vector<unsigned char>> parts;
  int springs = 0;  // nonzero carried springs
};
const char* const kParts[] = {"slot_id", "offset",     "j",     "sx",        "sy",
                              "hist",    "rev_offset", "rev_k", "first_row", "carry_off"};

Built snapshot(const State& s) {
  const PairList& L = s.near;
  Built b;
  b.parts = {bytes(s.slot_id),   bytes(L.offset),   bytes(L.j),          bytes(L.sx),
             bytes(L.sy),        bytes(L.hist),     bytes(L.rev_offset), bytes(L.rev_k),
             bytes(L.first_row), bytes(s.carry_off)};
  for (const Vec3& h : L.hist) b.springs += !h.isZero(0.0);
  return b;
}

constexpr int kSteps = 4000;

// the lists after `rebuilds` forced builds at the state reached by kSteps steps, one snapshot
// per build
std::vector<Built> builds(int threads, const std::string& storage, int rebuilds) {
  const Model m = settling_model(threads, storage);
  State s = make_state(m);
  std::optional<ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  ThreadPool* p = pool ? &*pool : nullptr;
  initialize(m, s, p);
  for (int k = 0; k < kSteps; ++k) step(m, s, p);
  std::vector<Built> out;
  for (int r = 0; r < rebuilds; ++r) {
    rebuild_lists(m, s, p);
    out.push_back(snapshot(s));
  }
  return out;
}

void expect_same_builds(const std::string& storage) {
  const std::vector<Built> one = builds(1, storage, 1);
  ASSERT_EQ(one.size(), 1u);
  ASSERT_EQ(one[0].parts.size(), std::size(kParts));
  // the bed is in contact and the springs are loaded (the carry-over has work to do)
  EXPECT_GT(one[0].springs, 1000) << storage << " springs " << one[0].springs;
  for (const int threads : {2, 3}) {
    const std::vector<Built> many = builds(threads, storage, 25);
    for (size_t r = 0; r < many.size(); ++r)
      for (size_t k = 0; k < many[r].parts.size(); ++k)
        ASSERT_TRUE(many[r].parts[k] == one[0].parts[k])
            << kParts[k] << " differs on " << threads << " threads, build " << r << ", " << storage;
  }
}

TEST(NearListThreads, SameListAndCarriedSpringsForAnyThreadCountInCellOrder) {
  expect_same_builds("STORAGE_SPATIAL");
}

TEST(NearListThreads, SameListAndCarriedSpringsForAnyThreadCountById) {
  expect_same_builds("STORAGE_BY_ID");
}

// the skin criterion the force stage takes as it moves the particles (for the next step's
// list check) is the criterion over the whole state at that check, on one thread and on
// two, and it is known at every check of a velocity Verlet run
TEST(NearListThreads, SkinCriterionFromTheForceStageIsTheStatesOwn) {
  for (const int threads : {1, 2}) {
    const Model m = settling_model(threads, "STORAGE_SPATIAL");
    State s = make_state(m);
    std::optional<ThreadPool> pool;
    if (threads > 1) pool.emplace(threads);
    ThreadPool* p = pool ? &*pool : nullptr;
    initialize(m, s, p);
    int checks = 0, moved = 0;
    for (int k = 0; k < 3000; ++k) {
      if (s.step > 0 && s.step % m.every_neighbor == 0) {
        ASSERT_EQ(s.moved_step, s.step) << threads << " threads, step " << s.step;
        ASSERT_EQ(s.moved, moved_beyond_half_skin(m, s, 0, m.n)) << "step " << s.step;
        ++checks;
        moved += s.moved;
      }
      step(m, s, p);
    }
    EXPECT_GT(checks, 100) << threads;
    EXPECT_GT(moved, 5) << threads;           // lists rebuilt on its answer
    EXPECT_GT(checks - moved, 5) << threads;  // and kept
  }
}

}  // namespace
}  // namespace magfilt
