// particle_storage_test.cc: the storage order of the state (core/step/particle_order.h) is
// invisible in the results. A run with the state re-sorted into cell order at every list
// build gives the same bits as a run stored by id: the same samples, the same final
// particles, the same result, for a frictional filtration with rotation, and for a magnetic
// one with mutual moments and the held far dipole part; with 1 and 2 threads; and across
// a checkpoint taken while the storage is re-sorted.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/json_util.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/step/checkpoint.h"
#include "core/step/parallel.h"
#include "core/step/particle_order.h"
#include "core/step/step.h"

namespace magfilt {
namespace {

// 400 frictional 10 um beads with rotation settling into a cake at 10 kPa (the quickstart's
// physics, more particles so that the cake's contact network is rearranged by the flow)
std::string frictional_filtration() {
  return R"({"domain": {"lx_m": 8e-5, "ly_m": 8e-5, "liquid_height_m": 4e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 400, "seed": 3,
                  "distribution": "NORMAL", "diameter_sigma_m": 1e-6},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "lambda0_rel": 0.01, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.2, "rotation": true},
    "process": {"mode": "CONSTANT_PRESSURE", "pressure_pa": 1e4, "medium_resistance_per_m": 1e10},
    "numerics": {"sample_interval_s": 0.002},
    "stop": {"end_time_s": 1.0, "max_steps": 6000}})";
}

// the paper's fig. 6 beads at 0.1 T with mutual moments: dipole near part every step, the
// far part held over its interval, moments iterated over the far list
std::string magnetic_filtration() {
  return R"({"domain": {"lx_m": 5e-6, "ly_m": 5e-6, "liquid_height_m": 6.3e-5},
    "particles": {"density_kg_m3": 1500, "diameter_m": 1e-6, "count": 300, "seed": 6},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "lambda0_rel": 0.01, "restitution": 0.5,
                "friction_static": 0.3, "friction_dynamic": 0.2},
    "magnetic": {"b_t": 0.1, "dir_z": 1, "law": "LANGEVIN", "mass_susceptibility_m3_per_kg": 5e-4,
                 "saturation_a_m2_per_kg": 30, "moment_model": "MUTUAL"},
    "process": {"mode": "CONSTANT_PRESSURE", "pressure_pa": 1.6e5, "medium_resistance_per_m": 1e10},
    "numerics": {"sample_interval_s": 2e-5, "force_tolerance": 0.01, "cutoff_tolerance_only": true},
    "stop": {"end_time_s": 0.05, "max_steps": 8000}})";
}

v1::Scene scene(const std::string& json, const std::string& storage, int threads) {
  v1::Scene sc;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &sc).ok()) << json;
  v1::ParticleStorage order;
  EXPECT_TRUE(v1::ParticleStorage_Parse(storage, &order)) << storage;
  sc.mutable_numerics()->set_particle_storage(order);
  sc.mutable_numerics()->set_threads(threads);
  sc.mutable_numerics()->set_threads_fixed(true);  // every step on the threads
  return sc;
}

struct Collect : RunSink {
  std::vector<v1::Sample> samples;
  void on_sample(const v1::Sample& s) override { samples.push_back(s); }
};

// deterministic: the result's metrics map in key order
std::string bytes(const google::protobuf::Message& msg) {
  std::string b;
  {
    google::protobuf::io::StringOutputStream raw(&b);
    google::protobuf::io::CodedOutputStream out(&raw);
    out.SetSerializationDeterministic(true);
    EXPECT_TRUE(msg.SerializeToCodedStream(&out));
  }
  return b;
}

// everything a user sees of a run, serialized: samples, final particles, result metrics
// that do not measure time
std::string visible(const v1::Scene& sc) {
  Collect sink;
  RunOptions opts;
  opts.cores = 2;
  const RunOutcome out = run_scene(sc, sink, opts);
  EXPECT_EQ(out.status, RunOutcome::Status::kSucceeded) << out.error;
  std::string all;
  for (v1::Sample x : sink.samples) all += bytes(x);
  for (const v1::Particle& p : out.particles) all += bytes(p);
  v1::Result r = out.result;
  r.clear_wall_time_s();
  r.clear_particle_steps_per_s();
  for (const char* k : {"pore_flow_wall_s", "tortuosity_wall_s"}) r.mutable_metrics()->erase(k);
  all += bytes(r);
  EXPECT_GT(sink.samples.size(), 3u);
  return all;
}

TEST(ParticleStorage, FrictionalFiltrationIdenticalInEveryStorageOrder) {
  const std::string by_id = visible(scene(frictional_filtration(), "STORAGE_BY_ID", 1));
  EXPECT_EQ(visible(scene(frictional_filtration(), "STORAGE_SPATIAL", 1)), by_id);
  EXPECT_EQ(visible(scene(frictional_filtration(), "STORAGE_SPATIAL", 2)), by_id);
}

TEST(ParticleStorage, MagneticFiltrationIdenticalInEveryStorageOrder) {
  const std::string by_id = visible(scene(magnetic_filtration(), "STORAGE_BY_ID", 1));
  EXPECT_EQ(visible(scene(magnetic_filtration(), "STORAGE_SPATIAL", 1)), by_id);
  EXPECT_EQ(visible(scene(magnetic_filtration(), "STORAGE_SPATIAL", 2)), by_id);
}

// fnv-1a over the positions, velocities, spins and moments, by particle id
uint64_t hash_by_id(const State& s) {
  uint64_t h = 1469598103934665603ULL;
  auto add = [&](const std::vector<Vec3>& a) {
    for (size_t id = 0; id < a.size(); ++id) {
      unsigned char b[sizeof(Vec3)];
      std::memcpy(b, a[s.index_of[id]].data(), sizeof(Vec3));
      for (unsigned char c : b) h = (h ^ c) * 1099511628211ULL;
    }
  };
  for (const auto* a : {&s.x, &s.v, &s.omega, &s.m}) add(*a);
  return h;
}

// the stepping loop itself: the spatial storage is really re-sorted (and not by id), its
// lists index it in order, and a checkpoint taken in it resumes to the same bits
TEST(ParticleStorage, SpatialStorageIsSortedAndResumesFromACheckpoint) {
  for (const std::string& json : {frictional_filtration(), magnetic_filtration()}) {
    const Model by_id = compile(scene(json, "STORAGE_BY_ID", 1));
    const Model spatial = compile(scene(json, "STORAGE_SPATIAL", 1));
    ASSERT_FALSE(by_id.spatial_storage);
    ASSERT_TRUE(spatial.spatial_storage);
    State a = make_state(by_id), b = make_state(spatial);
    initialize(by_id, a);
    initialize(spatial, b);
    std::string saved;
    for (int k = 0; k < 3000; ++k) {
      step(by_id, a);
      step(spatial, b);
      if (k == 1500) saved = save_checkpoint(spatial, b);
    }
    EXPECT_TRUE(storage_in_id_order(a));
    EXPECT_FALSE(storage_in_id_order(b));
    EXPECT_GT(b.near.builds, 2);
    // right after a build the slots are the storage indices; in between they stay so
    // unless the far list deferred the re-sort (a magnetic scene)
    if (!spatial.on.dipole)
      for (int p = 0; p < spatial.n; ++p) ASSERT_EQ(b.slot_id[p], p);
    for (int i = 0; i < spatial.n; ++i) {
      ASSERT_EQ(b.index_of[b.id[i]], i);
      ASSERT_EQ(b.props.radius[i], spatial.radius[b.id[i]]);
    }
    EXPECT_EQ(hash_by_id(b), hash_by_id(a));
    EXPECT_EQ(b.kinetic_energy, a.kinetic_energy);

    State c = make_state(spatial);
    restore_checkpoint(spatial, saved, c);
    for (int k = 1501; k < 3000; ++k) step(spatial, c);
    EXPECT_EQ(hash_by_id(c), hash_by_id(a));
    // back in id order (the end of a run): the same state, and stepping on stays identical
    restore_id_order(spatial, c);
    EXPECT_TRUE(storage_in_id_order(c));
    EXPECT_EQ(hash_by_id(c), hash_by_id(a));
    for (int k = 0; k < 300; ++k) {
      step(by_id, a);
      step(spatial, c);
    }
    EXPECT_EQ(hash_by_id(c), hash_by_id(a));
  }
}

}  // namespace
}  // namespace magfilt
