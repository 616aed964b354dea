// scene_json.cc: scene JSON parsing with --set overrides.
#include "io/scene_json.h"

#include <algorithm>
#include <fstream>
#include <vector>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "core/utf8.h"
#include "io/proto_json.h"
#include "io/scene_check.h"
#include "io/set_override.h"

namespace magfilt::io {
namespace pbu = google::protobuf::util;

namespace {

// the parser echoes a bad value whole: a megabyte string would make a megabyte message.
std::string clipped(std::string_view msg) {
  constexpr size_t kMax = 400;
  if (msg.size() <= kMax) return std::string(msg);
  return std::string(msg.substr(0, kMax)) + "... (" + std::to_string(msg.size()) +
         " bytes of message clipped)";
}

// finds an array directly inside an array (a scene has no lists of lists; protobuf's parser
// flattens one, reading [[]] as an empty list). SAX: memory grows with the depth only.
class NestedArrayFinder {
 public:
  using json = nlohmann::json;
  std::string found;  // the path of the inner array, e.g. "particles.explicit[0]"

  bool start_array(size_t) {
    if (!levels_.empty() && levels_.back().array) {
      value();
      found = path();
      return false;  // stop here
    }
    value();
    levels_.push_back({true, "", -1});
    return true;
  }
  bool end_array() { return pop(); }
  bool start_object(size_t) {
    value();
    levels_.push_back({false, "", -1});
    return true;
  }
  bool key(std::string& k) {
    levels_.back().key = k;
    return true;
  }
  bool end_object() { return pop(); }
  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const std::string&) { return value(); }
  bool string(std::string&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool parse_error(size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

 private:
  struct Level {
    bool array;
    std::string key;
    long index;
  };
  // a value starts in the innermost container: an array counts it
  bool value() {
    if (!levels_.empty() && levels_.back().array) ++levels_.back().index;
    return true;
  }
  bool pop() {
    levels_.pop_back();
    return true;
  }
  std::string path() const {
    std::string p;
    for (const auto& l : levels_) {
      if (l.array) {
        p += "[" + std::to_string(l.index) + "]";
      } else {
        p += (p.empty() ? "" : ".") + l.key;
      }
    }
    return p;
  }
  std::vector<Level> levels_;
};

}  // namespace

v1::Scene scene_from_json(const std::string& json_text) {
  if (json_text.size() > kMaxSceneBytes) {
    throw SceneError("scene JSON: " + std::to_string(json_text.size()) + " bytes; at most " +
                     std::to_string(kMaxSceneBytes) + " (64 MiB) are accepted");
  }
  // the parser says only "non UTF-8 code points"; the line and column find the field
  if (const auto at = utf8_invalid_at(json_text)) {
    const size_t line_start = json_text.rfind('\n', *at);
    const size_t line = 1 + std::count(json_text.begin(), json_text.begin() + long(*at), '\n');
    const size_t column = *at - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
    throw SceneError("scene JSON: line " + std::to_string(line) + ", column " +
                     std::to_string(column) + ": " + utf8_problem(json_text) +
                     "; scene text (name) must be UTF-8");
  }
  v1::Scene scene;
  pbu::JsonParseOptions opts;
  opts.ignore_unknown_fields = false;
  std::string checked;
  try {
    checked = check_scene_json(json_text);
  } catch (const SceneError& e) {
    throw SceneError("scene JSON: " + clipped(e.what()));
  }
  auto st = pbu::JsonStringToMessage(checked, &scene, opts);
  if (!st.ok()) throw SceneError("scene JSON: " + clipped(std::string(st.message())));
  NestedArrayFinder nested;
  nlohmann::json::sax_parse(json_text, &nested);
  if (!nested.found.empty()) {
    throw SceneError("scene JSON: " + nested.found +
                     ": an array inside an array (a list of the scene is one array of objects "
                     "or numbers)");
  }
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
  // read in blocks up to one byte past the limit (a pipe has no size to ask for first)
  std::string out;
  char buf[1 << 16];
  while (in && out.size() <= kMaxSceneBytes) {
    in.read(buf, sizeof buf);
    out.append(buf, size_t(in.gcount()));
  }
  if (in.bad()) throw SceneError(path + ": read error");
  if (out.size() > kMaxSceneBytes) {
    throw SceneError(path + ": larger than " + std::to_string(kMaxSceneBytes) +
                     " bytes (64 MiB), the most a scene file may hold");
  }
  return out;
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
