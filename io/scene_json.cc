// scene_json.cc: scene JSON parsing with --set overrides.
#include "io/scene_json.h"

#include <fstream>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "io/proto_json.h"
#include "io/scene_check.h"
#include "io/set_override.h"

namespace magfilt::io {
namespace pbu = google::protobuf::util;

v1::Scene scene_from_json(const std::string& json_text) {
  v1::Scene scene;
  pbu::JsonParseOptions opts;
  opts.ignore_unknown_fields = false;
  auto st = pbu::JsonStringToMessage(check_scene_json(json_text), &scene, opts);
  if (!st.ok()) throw SceneError("scene JSON: " + std::string(st.message()));
  return scene;
}

v1::Scene scene_with_overrides(const std::string& json_text, const std::vector<std::string>& sets) {
  v1::Scene scene = scene_from_json(json_text);
  if (sets.empty()) return scene;
  // re-emit with proto field names so --set paths match however the file spelled them.
  std::string tree = canonical_json(scene);
  for (const auto& s : sets) tree = apply_set(tree, parse_set(s));
  try {
    return scene_from_json(tree);
  } catch (const SceneError& e) {
    throw SceneError(std::string("after --set: ") + e.what());
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SceneError(path + ": read error");
  return ss.str();
}

v1::Scene load_scene_file(const std::string& path, const std::vector<std::string>& sets) {
  std::string text = read_file(path);
  try {
    return scene_with_overrides(text, sets);
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  }
}

}  // namespace magfilt::io
