// hostile_input_test.cc: the rows of docs/operations.md "Hostile input", one test each: bad
// scene files and --set arguments given to magfilt-sim (its exit code and stderr), and bad
// requests to magfiltd (the gRPC status and message). Every refusal names the field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "io/proto_json.h"
#include "io/scene_json.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

// ---- magfilt-sim: scene files and --set ----------------------------------------------

struct SimRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

std::string quoted(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// magfilt-sim SCENE --out DIR ARGS...: the scenes below are refused before any run.
SimRun sim(const std::string& scene_path, const std::vector<std::string>& args = {}) {
  static TempDir out;
  std::string cmd =
      quoted(MAGFILT_SIM_PATH) + " " + quoted(scene_path) + " --out " + quoted(out.path() + "/run");
  for (const auto& a : args) cmd += " " + quoted(a);
  cmd += " 2>&1";
  SimRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

class HostileFile : public ::testing::Test {
 protected:
  // writes the text as a scene file and runs magfilt-sim on it.
  SimRun run_text(const std::string& text, const std::vector<std::string>& args = {}) {
    const std::string path = dir_.path() + "/scene.json";
    std::ofstream(path, std::ios::binary) << text;
    return sim(path, args);
  }
  // the tiny service scene with the --set arguments.
  SimRun run_set(const std::vector<std::string>& sets) {
    std::vector<std::string> args;
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return run_text(io::to_json(tiny_scene(), true), args);
  }
  TempDir dir_;
};

// exit code 2 (bad input) and every fragment in the message.
void expect_refused(const SimRun& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const auto& f : fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << "'" << f << "' not in: " << r.output;
}

TEST_F(HostileFile, MalformedJson) {
  expect_refused(run_text(R"({"domain": {"lx_m": 1e-4,)"), {"scene.json: scene JSON:"});
}

TEST_F(HostileFile, UnknownField) {
  expect_refused(run_text(R"({"domain": {"lx_m": 1e-4, "bogus_m": 1}})"),
                 {"scene JSON: domain.bogus_m: no such field (domain has lx_m, ly_m,"});
}

TEST_F(HostileFile, UnknownSetPath) {
  expect_refused(run_set({"process.bogus=1"}),
                 {"after --set: scene JSON: process.bogus: no such field (process has mode,"});
}

TEST_F(HostileFile, NanDiameter) {
  expect_refused(run_set({"particles.diameter_m=NaN"}),
                 {"particles.diameter_m: must be in (1e-08, 0.01] (got nan)"});
}

TEST_F(HostileFile, InfinityPressure) {
  expect_refused(run_set({"process.pressure_pa=Infinity"}),
                 {"process.pressure_pa: must be in [0, 1e+07] (got inf)"});
}

TEST_F(HostileFile, NumberOutOfDoubleRange) {
  expect_refused(run_set({"particles.diameter_m=1e999"}),
                 {"(particles.diameter_m): invalid value", "for type TYPE_DOUBLE"});
}

TEST_F(HostileFile, NegativeDiameter) {
  expect_refused(run_set({"particles.diameter_m=-1e-5"}),
                 {"particles.diameter_m: must be in (1e-08, 0.01] (got -1e-05)"});
}

TEST_F(HostileFile, ZeroBoxLength) {
  expect_refused(run_set({"domain.lx_m=0"}), {"domain.lx_m: must be > 0 (got 0)"});
}

TEST_F(HostileFile, NegativeCount) {
  expect_refused(run_set({"particles.count=-5"}),
                 {"particles.count: must be in [0, 1e+06] (got -5)"});
}

TEST_F(HostileFile, HugeCount) {
  expect_refused(run_set({"particles.count=100000000"}),
                 {"particles.count: must be in [0, 1e+06] (got 1e+08)"});
}

TEST_F(HostileFile, CountBeyondInt32) {
  expect_refused(run_set({"particles.count=1e12"}),
                 {"(particles.count): invalid value 1000000000000 for type TYPE_INT32"});
}

// found by review: 0.5 of a 0.1 x 0.1 x 1 m box in 10 um spheres is 1e13 particles, drawn
// one by one before any count was checked (the run exhausted memory).
TEST_F(HostileFile, HugeSolidsFractionCount) {
  expect_refused(
      run_set({"particles.count=0", "particles.solids_volume_fraction=0.5", "domain.lx_m=0.1",
               "domain.ly_m=0.1", "domain.liquid_height_m=1"}),
      {"particles.solids_volume_fraction: gives about 9.5493e+12 particles", "at most 1e+06"});
}

TEST_F(HostileFile, OverlappingExplicitParticles) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  for (int i = 0; i < 2; ++i) {
    auto* e = s.mutable_particles()->add_explicit_();
    e->set_x_m(5e-5);
    e->set_y_m(5e-5);
    e->set_z_m(1e-4 + i * 2e-6);
  }
  expect_refused(run_text(io::to_json(s, true)),
                 {"particles.explicit[1]: overlaps particles.explicit[0] by 0.8 of the smaller "
                  "diameter; at most contact.max_overlap_rel (0.05)"});
}

TEST_F(HostileFile, TimeStepAboveRange) {
  expect_refused(run_set({"numerics.dt_s=1"}), {"numerics.dt_s: must be in (0, 0.01] (got 1)"});
}

TEST_F(HostileFile, TimeStepAboveStability) {
  expect_refused(run_set({"numerics.dt_s=1e-3"}),
                 {"numerics.dt_s: must be <=", "the stability limit of", "(got 0.001)"});
}

// found by review: in range and stable, but 2e298 steps: a run that never ends.
TEST_F(HostileFile, TimeStepTiny) {
  expect_refused(
      run_set({"numerics.dt_s=1e-300"}),
      {"numerics.dt_s: gives 2e+298 steps of 1e-300 s", "at most 1e+10", "stop.max_steps"});
}

TEST_F(HostileFile, MegabyteName) {
  v1::Scene s = tiny_scene();
  s.set_name(std::string(1 << 20, 'x'));
  expect_refused(run_text(io::to_json(s, true)),
                 {"name: must be at most 200 characters (got 1048576)"});
}

TEST_F(HostileFile, MegabyteStringInNumberField) {
  const std::string text = io::to_json(tiny_scene(), true);
  const std::string big = R"({"particles": {"diameter_m": ")" + std::string(1 << 20, '7') + "\"}}";
  const SimRun r = run_text(big);
  expect_refused(r, {"(particles.diameter_m): invalid value", "bytes of message clipped"});
  EXPECT_LT(r.output.size(), 2000u);
}

// the value is longer than one command-line argument may be (128 KiB): io's check.
TEST_F(HostileFile, MegabyteSetValue) {
  try {
    io::scene_with_overrides(io::to_json(tiny_scene(), false),
                             {"name=" + std::string(1 << 20, 'x')});
    FAIL() << "accepted";
  } catch (const io::SceneError& e) {
    EXPECT_STREQ(e.what(), "--set name: the value has 1048576 bytes; at most 65536 are accepted");
  }
}

TEST_F(HostileFile, SceneFileOver64MiB) {
  const std::string path = dir_.path() + "/big.json";
  {
    std::ofstream f(path, std::ios::binary);
    f << "{\"name\": \"";
    f.seekp(std::streamoff(io::kMaxSceneBytes) + 16);
    f << "\"}";
  }
  expect_refused(sim(path), {"big.json: larger than 67108864 bytes (64 MiB)"});
}

TEST_F(HostileFile, DeeplyNestedArray) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  expect_refused(run_text(deep), {"scene JSON:", "Root element must be a message"});
}

TEST_F(HostileFile, DeeplyNestedInField) {
  const std::string deep =
      R"({"name": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
  expect_refused(run_text(deep), {"scene JSON: name: Proto field is not repeating"});
}

TEST_F(HostileFile, DeeplyNestedObject) {
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += R"({"domain": )";
  deep += std::string(100000, '}');
  expect_refused(run_text(deep),
                 {"scene JSON: Message too deep. Max recursion depth reached for key 'domain'"});
}

TEST_F(HostileFile, DeeplyNestedInRepeatedField) {
  const std::string deep =
      R"({"particles": {"explicit": )" + std::string(100000, '[') + std::string(100000, ']') + "}}";
  expect_refused(run_text(deep), {"scene JSON: particles.explicit[0]: an array inside an array"});
}

// a nested value in --set is parsed (without recursion), found neither number nor bool,
// and set as a string: 30000 levels, under the 64 KiB a value may have.
TEST_F(HostileFile, DeeplyNestedSetValue) {
  expect_refused(
      run_set({"particles.diameter_m=" + std::string(30000, '[') + std::string(30000, ']')}),
      {"(particles.diameter_m): invalid value \"[[[[", "bytes of message clipped"});
}

TEST_F(HostileFile, InvalidUtf8InSceneName) {
  expect_refused(run_text("{\n  \"name\": \"caf\xff\"\n}"),
                 {"scene JSON: line 2, column 15: is not valid UTF-8 (byte 0xff at offset 16)"});
}

TEST_F(HostileFile, LoneSurrogateEscapeInSceneName) {
  expect_refused(run_text(R"({"name": "a\ud800b"})"), {"scene JSON: Missing low surrogate."});
}

// found by the fuzzer: the JSON writer threw through main (abort, exit 134).
TEST_F(HostileFile, InvalidUtf8InSetValue) {
  expect_refused(run_set({"name=caf\xff"}),
                 {"--set name: the value is not valid UTF-8 (byte 0xff at offset 3)"});
}

TEST_F(HostileFile, InvalidUtf8InSetPath) {
  expect_refused(run_set({"na\xffme=1"}), {"--set: the path is not valid UTF-8"});
}

TEST_F(HostileFile, SetIndexOutOfRange) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  for (int i = 0; i < 2; ++i) {
    auto* e = s.mutable_particles()->add_explicit_();
    e->set_x_m(2.5e-5 + i * 5e-5);
    e->set_y_m(5e-5);
    e->set_z_m(1e-4);
  }
  expect_refused(run_text(io::to_json(s, true), {"--set", "particles.explicit.3.x_m=1"}),
                 {"--set particles.explicit.3.x_m: index 3 out of range (array "
                  "particles.explicit has 2 elements)"});
}

// protobuf's parser flattens [[...]] in a repeated field: [[]] was an empty list, and the
// scene a run without particles. Refused by io/ (found by review of the nesting rows).
TEST_F(HostileFile, ArrayInsideArray) {
  expect_refused(run_text(R"({"particles": {"explicit": [[{"x_m": 1e-5}]]}})"),
                 {"scene JSON: particles.explicit[0]: an array inside an array"});
}

}  // namespace
}  // namespace magfilt
