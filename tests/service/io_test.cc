// io_test.cc: --set parsing and application, scene JSON, canonical JSON, sha256, CSV.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include <nlohmann/json.hpp>

#include "io/csv.h"
#include "io/proto_json.h"
#include "io/scene_check.h"
#include "io/scene_json.h"
#include "io/set_override.h"
#include "io/sha256.h"

namespace magfilt::io {
namespace {

nlohmann::json value_of(const SetOverride& s) { return nlohmann::json::parse(s.value_json); }

// apply_set on a parsed tree (the library works on JSON text).
void set_in(nlohmann::json& tree, const SetOverride& s) {
  tree = nlohmann::json::parse(apply_set(tree.dump(), s));
}

TEST(SetOverride, ParsesNumbersBoolsAndStrings) {
  auto a = parse_set("process.pressure_pa=1.6e5");
  EXPECT_EQ(a.path, (std::vector<std::string>{"process", "pressure_pa"}));
  ASSERT_TRUE(value_of(a).is_number());
  EXPECT_DOUBLE_EQ(value_of(a).get<double>(), 1.6e5);
  auto b = parse_set("fluid.no_drag=true");
  ASSERT_TRUE(value_of(b).is_boolean());
  EXPECT_TRUE(value_of(b).get<bool>());
  auto c = parse_set("numerics.integrator=ABM3");
  ASSERT_TRUE(value_of(c).is_string());
  EXPECT_EQ(value_of(c).get<std::string>(), "ABM3");
  // a JSON-looking value that is neither number nor bool stays a string.
  auto d = parse_set("name=[1,2]");
  ASSERT_TRUE(value_of(d).is_string());
  EXPECT_EQ(value_of(d).get<std::string>(), "[1,2]");
  auto e = parse_set("name=a=b");
  EXPECT_EQ(e.path, (std::vector<std::string>{"name"}));
  EXPECT_EQ(value_of(e).get<std::string>(), "a=b");
  auto f = parse_set("particles.count=-3");
  EXPECT_EQ(value_of(f).get<int>(), -3);
}

TEST(SetOverride, RejectsMalformedArguments) {
  EXPECT_THROW(parse_set("process.pressure_pa"), SceneError);
  EXPECT_THROW(parse_set("=1"), SceneError);
  EXPECT_THROW(parse_set("process..pressure_pa=1"), SceneError);
  EXPECT_THROW(parse_set("process.=1"), SceneError);
}

TEST(SetOverride, CreatesObjectsAndReplacesValues) {
  nlohmann::json tree = {{"process", {{"pressure_pa", 1.0}}}, {"name", "x"}};
  set_in(tree, parse_set("process.pressure_pa=2"));
  set_in(tree, parse_set("magnetic.b_t=0.1"));
  set_in(tree, parse_set("a.b.c=true"));
  EXPECT_EQ(tree["process"]["pressure_pa"], 2);
  EXPECT_DOUBLE_EQ(tree["magnetic"]["b_t"].get<double>(), 0.1);
  EXPECT_EQ(tree["a"]["b"]["c"], true);
  // through a string: an error naming the offending prefix.
  try {
    set_in(tree, parse_set("name.first=1"));
    FAIL() << "expected SceneError";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("name is not an object"), std::string::npos) << e.what();
  }
  // array elements by index; out of range is an error.
  tree["list"] = nlohmann::json::array({nlohmann::json::object(), nlohmann::json::object()});
  set_in(tree, parse_set("list.1.x_m=5e-6"));
  EXPECT_DOUBLE_EQ(tree["list"][1]["x_m"].get<double>(), 5e-6);
  EXPECT_THROW(set_in(tree, parse_set("list.2.x_m=1")), SceneError);
}

const char* kScene = R"({
  "name": "t",
  "particles": {"diameter_m": 1e-5, "count": 20, "densityKgM3": 2500},
  "process": {"mode": "CONSTANT_PRESSURE", "pressure_pa": 1e5},
  "stop": {"end_time_s": 0.01}
})";

TEST(SceneJson, OverridesApplyWhateverTheFileSpelling) {
  auto s = scene_with_overrides(
      kScene, {"process.pressure_pa=1.6e5", "numerics.integrator=ABM3", "magnetic.b_t=0.1",
               "particles.density_kg_m3=3000", "particles.count=40", "particles.seed=7"});
  EXPECT_DOUBLE_EQ(s.process().pressure_pa(), 1.6e5);
  EXPECT_EQ(s.process().mode(), v1::CONSTANT_PRESSURE);
  EXPECT_EQ(s.numerics().integrator(), v1::ABM3);
  EXPECT_DOUBLE_EQ(s.magnetic().b_t(), 0.1);
  // the file's lowerCamel densityKgM3 is the same field as the --set's snake_case.
  EXPECT_DOUBLE_EQ(s.particles().density_kg_m3(), 3000);
  EXPECT_EQ(s.particles().count(), 40);
  EXPECT_EQ(s.particles().seed(), 7u);
  EXPECT_DOUBLE_EQ(s.particles().diameter_m(), 1e-5);
}

TEST(SceneJson, RejectsUnknownFieldsAndBadValues) {
  EXPECT_THROW(scene_from_json(R"({"particles": {"diameter": 1e-5}})"), SceneError);
  EXPECT_THROW(scene_from_json(R"({"nonsense": 1})"), SceneError);
  EXPECT_THROW(scene_from_json("{"), SceneError);
  EXPECT_THROW(scene_with_overrides(kScene, {"process.presure_pa=1"}), SceneError);
  EXPECT_THROW(scene_with_overrides(kScene, {"numerics.integrator=RK4"}), SceneError);
  EXPECT_THROW(scene_with_overrides(kScene, {"particles.count=many"}), SceneError);
  try {
    scene_with_overrides(kScene, {"process.presure_pa=1"});
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("presure_pa"), std::string::npos) << e.what();
  }
}

std::string error_of(const std::vector<std::string>& sets) {
  try {
    scene_with_overrides(kScene, sets);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneJson, UnknownFieldSuggestsTheClosestAndListsTheFields) {
  const std::string e = error_of({"process.presure_pa=1"});
  EXPECT_NE(e.find("process.presure_pa: no such field; did you mean process.pressure_pa?"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("(process has mode, pressure_pa,"), std::string::npos) << e;
  // nothing close: no suggestion, the list only
  const std::string far = error_of({"process.zzzzzzzzzz=1"});
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
  EXPECT_NE(far.find("process has mode"), std::string::npos) << far;
  // a misspelt top-level message, and an unknown field in the file itself (camelCase too)
  EXPECT_NE(error_of({"procss.pressure_pa=1"}).find("did you mean process?"), std::string::npos);
  try {
    scene_from_json(R"({"particles": {"diametreM": 1e-5}})");
    ADD_FAILURE() << "parsed";
  } catch (const SceneError& x) {
    EXPECT_NE(std::string(x.what()).find("did you mean particles.diameter_m?"), std::string::npos)
        << x.what();
  }
  EXPECT_EQ(closest_name("seeed", {"count", "seed", "explicit"}), "seed");
  EXPECT_EQ(closest_name("q", {"count", "seed"}), "");
}

TEST(SceneJson, EnumValuesMatchInAnyCaseAndUnknownOnesListTheValues) {
  EXPECT_EQ(scene_with_overrides(kScene, {"numerics.integrator=abm3"}).numerics().integrator(),
            v1::ABM3);
  EXPECT_EQ(scene_from_json(R"({"numerics": {"integrator": "Beeman"}})").numerics().integrator(),
            v1::BEEMAN);
  const std::string e = error_of({"numerics.integrator=RK4"});
  EXPECT_NE(e.find("numerics.integrator: \"RK4\" is not a value of Integrator; one of "
                   "VELOCITY_VERLET, ABM3, BEEMAN, EULER"),
            std::string::npos)
      << e;
}

TEST(SceneJson, CanonicalJsonIsStable) {
  auto a = scene_from_json(kScene);
  auto b = scene_from_json(
      R"({"stop": {"end_time_s": 0.01}, "process": {"pressure_pa": 1e5, "mode": 2},
          "particles": {"density_kg_m3": 2500, "count": 20, "diameter_m": 1e-5}, "name": "t"})");
  EXPECT_EQ(canonical_json(a), canonical_json(b));
  EXPECT_EQ(sha256_hex(canonical_json(a)), sha256_hex(canonical_json(b)));
  // defaults are omitted, proto field names kept.
  EXPECT_EQ(canonical_json(a).find("magnetic"), std::string::npos);
  EXPECT_NE(canonical_json(a).find("\"density_kg_m3\":2500"), std::string::npos);
  auto c = scene_with_overrides(kScene, {"stop.end_time_s=0.02"});
  EXPECT_NE(canonical_json(a), canonical_json(c));
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Csv, RowsMatchTheHeaderAndRoundTrip) {
  v1::Sample s;
  s.set_seq(3);
  s.set_t_s(0.1 + 0.2);
  s.set_step(42);
  s.set_cake_porosity(0.4123456789012345);
  s.set_cake_particles(17);
  auto count = [](const std::string& line) { return std::count(line.begin(), line.end(), ','); };
  std::string row = samples_csv_row(s);
  EXPECT_EQ(count(samples_csv_header()), count(row));
  EXPECT_EQ(samples_csv_header().rfind("seq,t_s,step,", 0), 0u);
  // doubles are written exactly.
  EXPECT_EQ(row.rfind("3,0.30000000000000004,42,", 0), 0u) << row;
  EXPECT_NE(row.find(",0.4123456789012345,"), std::string::npos) << row;
  EXPECT_EQ(row.substr(row.size() - 4), ",17\n");
  v1::Particle p;
  p.set_id(5);
  p.set_diameter_m(1e-5);
  p.set_x_m(0.5);
  p.set_y_m(0.25);
  p.set_z_m(1e-4);
  p.set_vx_m_per_s(-1);
  p.set_vz_m_per_s(2);
  EXPECT_EQ(particles_csv_header(), "id,diameter_m,x_m,y_m,z_m,vx_m_per_s,vy_m_per_s,vz_m_per_s\n");
  EXPECT_EQ(particles_csv_row(p), "5,1e-05,0.5,0.25,0.0001,-1,0,2\n");
}

// the text of every double is the one a search over every precision 6-17 of "%.*g"
// finds first (the format files written before have): random bit patterns over the whole
// range, subnormals, powers of two (their round-trip interval is lopsided), and values
// that need 6, 15, 16 or 17 digits.
TEST(Csv, ShortestDoubleIsTheFirstPrecisionThatReadsBack) {
  auto search = [](double v) {
    char buf[40];
    for (int prec = 6; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    return std::string(buf);
  };
  std::vector<double> values = {0.0,       -0.0,    1.0,     0.1,      0.1 + 0.2,         1e-5,
                                2.5e-7,    1e300,   1e-310,  5e-324,   1.0 / 3,           123456.0,
                                1234567.0, DBL_MAX, DBL_MIN, -DBL_MAX, 9007199254740993.0};
  for (int e = -1074; e <= 1023; e += 7) values.push_back(std::ldexp(1.0, e));
  std::mt19937_64 rng(12345);
  for (int k = 0; k < 20000; ++k) {
    const uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
    values.push_back(std::uniform_real_distribution<double>(-1, 1)(rng));
    const double rounded = std::round(1e6 * values.back()) / 1e6;  // 6 digits or fewer
    values.push_back(rounded);
    values.push_back(std::nextafter(rounded, 2.0));  // 16-17 digits
  }
  int checked = 0;
  for (const double v : values) {
    ASSERT_EQ(shortest_double(v), search(v)) << std::hexfloat << v;
    ++checked;
  }
  EXPECT_GT(checked, 60000);
  EXPECT_EQ(shortest_double(INFINITY), "inf");
  EXPECT_EQ(shortest_double(-INFINITY), "-inf");
}

}  // namespace
}  // namespace magfilt::io
