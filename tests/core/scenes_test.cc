// every scene shipped under scenes/ is a valid Scene JSON (unknown fields rejected) that
// passes validation and compiles: what the README and the docs tell users to run must run.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "core/api.h"
#include "core/model/compile.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files() {
  std::vector<fs::path> out;
  const fs::path root = fs::path(MAGFILT_SOURCE_DIR) / "scenes";
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(ShippedScenes, AllParseValidateAndCompile) {
  const auto files = scene_files();
  // at least the scenes RequiredScenesExist names and the three paper studies
  ASSERT_GE(files.size(), 7u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    magfilt::v1::Scene scene;
    google::protobuf::util::JsonParseOptions opt;
    opt.ignore_unknown_fields = false;
    const auto st = google::protobuf::util::JsonStringToMessage(text.str(), &scene, opt);
    ASSERT_TRUE(st.ok()) << st.ToString();
    const auto errors = magfilt::validate_scene(scene);
    EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors.front().to_string());
    if (errors.empty()) {
      const magfilt::Model m = magfilt::compile(scene);
      EXPECT_GT(m.dt, 0);
      EXPECT_LE(m.dt, m.dt_stable);
    }
  }
}

TEST(ShippedScenes, RequiredScenesExist) {
  for (const char* name : {"two-particle-collision.json", "stokes-settling.json",
                           "dipole-pair.json", "settling-bed.json", "quickstart.json"})
    EXPECT_TRUE(fs::exists(fs::path(MAGFILT_SOURCE_DIR) / "scenes" / name)) << name;
}
