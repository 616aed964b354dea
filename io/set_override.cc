// set_override.cc: --set PATH=VALUE parsing and application to a JSON tree.
#include "io/set_override.h"

#include <charconv>

#include <nlohmann/json.hpp>

#include "core/utf8.h"
#include "io/scene_json.h"

namespace magfilt::io {

SetOverride parse_set(const std::string& arg) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SceneError("--set " + arg + ": expected PATH=VALUE, e.g. process.pressure_pa=1.6e5");
  }
  SetOverride out;
  std::string path = arg.substr(0, eq);
  std::string value = arg.substr(eq + 1);
  // checked before either is quoted or echoed: the JSON writer rejects invalid UTF-8, and
  // a value longer than any scene field needs would only be echoed back in an error.
  if (auto why = utf8_problem(path); !why.empty()) throw SceneError("--set: the path " + why);
  if (auto why = utf8_problem(value); !why.empty())
    throw SceneError("--set " + path + ": the value " + why);
  if (value.size() > kMaxSetValueBytes) {
    throw SceneError("--set " + path + ": the value has " + std::to_string(value.size()) +
                     " bytes; at most " + std::to_string(kMaxSetValueBytes) + " are accepted");
  }
  // split the path at dots; every segment must be non-empty.
  size_t start = 0;
  while (true) {
    auto dot = path.find('.', start);
    std::string seg =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (seg.empty()) throw SceneError("--set " + arg + ": empty segment in path '" + path + "'");
    out.path.push_back(seg);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // numbers and bools become JSON numbers/bools; everything else is a string.
  nlohmann::json parsed = nlohmann::json::parse(value, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_discarded() && (parsed.is_number() || parsed.is_boolean())) {
    out.value_json = parsed.dump();
  } else {
    out.value_json = nlohmann::json(value).dump();
  }
  return out;
}

namespace {

bool is_index(const std::string& seg, size_t* out) {
  auto res = std::from_chars(seg.data(), seg.data() + seg.size(), *out);
  return res.ec == std::errc() && res.ptr == seg.data() + seg.size();
}

std::string joined(const std::vector<std::string>& path, size_t upto) {
  std::string s;
  for (size_t i = 0; i < upto && i < path.size(); ++i) s += (i ? "." : "") + path[i];
  return s;
}

// apply_set without the translation of the JSON library's exceptions.
std::string walk_and_set(std::string_view tree_json, const SetOverride& set) {
  nlohmann::json tree = nlohmann::json::parse(tree_json, nullptr, /*allow_exceptions=*/false);
  if (tree.is_discarded()) throw SceneError("--set: the scene is not valid JSON");
  nlohmann::json* node = &tree;
  for (size_t i = 0; i < set.path.size(); ++i) {
    const std::string& seg = set.path[i];
    size_t idx = 0;
    // walk into an existing array element by index.
    if (node->is_array() && is_index(seg, &idx)) {
      if (idx >= node->size()) {
        throw SceneError("--set " + joined(set.path, set.path.size()) + ": index " + seg +
                         " out of range (array " + joined(set.path, i) + " has " +
                         std::to_string(node->size()) + " elements)");
      }
      node = &(*node)[idx];
      continue;
    }
    if (node->is_null()) *node = nlohmann::json::object();
    if (!node->is_object()) {
      throw SceneError("--set " + joined(set.path, set.path.size()) + ": " +
                       (i == 0 ? std::string("scene") : joined(set.path, i)) + " is not an object");
    }
    node = &(*node)[seg];
  }
  *node = nlohmann::json::parse(set.value_json);
  return tree.dump();
}

}  // namespace

std::string apply_set(std::string_view tree_json, const SetOverride& set) {
  if (set.path.empty()) throw SceneError("--set: empty path");
  try {
    return walk_and_set(tree_json, set);
  } catch (const nlohmann::json::exception& e) {
    // invalid UTF-8 in a hand-made SetOverride or tree (parse_set rejects it earlier)
    throw SceneError("--set " + joined(set.path, set.path.size()) + ": " + e.what());
  }
}

}  // namespace magfilt::io
