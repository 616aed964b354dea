// scene_check.cc: descriptor-driven field and enum checks of scene JSON (scene_check.h).
#include "io/scene_check.h"

#include <algorithm>
#include <cctype>

#include <google/protobuf/descriptor.h>
#include <nlohmann/json.hpp>

#include "io/scene_json.h"
#include "magfilt/v1/scene.pb.h"

namespace magfilt::io {
namespace {

namespace gp = google::protobuf;
using nlohmann::json;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string at(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void check_enum(json& v, const gp::FieldDescriptor* f, const std::string& path, bool& changed) {
  if (!v.is_string()) return;  // numbers and null: the protobuf parser decides
  const gp::EnumDescriptor* e = f->enum_type();
  const std::string want = upper(v.get<std::string>());
  std::vector<std::string> names;
  for (int i = 0; i < e->value_count(); ++i) {
    const std::string& name = e->value(i)->name();
    if (name.size() < 12 || name.compare(name.size() - 12, 12, "_UNSPECIFIED") != 0)
      names.push_back(name);
    if (name == want) {
      if (v.get<std::string>() != name) v = name, changed = true;
      return;
    }
  }
  throw SceneError(path + ": \"" + v.get<std::string>() + "\" is not a value of " + e->name() +
                   "; one of " + list(names));
}

void check_message(json& obj, const gp::Descriptor* d, const std::string& path, bool& changed);

void check_value(json& v, const gp::FieldDescriptor* f, const std::string& path, bool& changed) {
  if (f->is_map()) return;  // user keys: nothing to check against the descriptor
  auto one = [&](json& x, const std::string& p) {
    if (f->type() == gp::FieldDescriptor::TYPE_ENUM) check_enum(x, f, p, changed);
    if (f->type() == gp::FieldDescriptor::TYPE_MESSAGE && x.is_object() &&
        f->message_type()->file()->package() == "magfilt.v1")
      check_message(x, f->message_type(), p, changed);
  };
  if (f->is_repeated() && v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) one(v[i], path + "[" + std::to_string(i) + "]");
  } else {
    one(v, path);
  }
}

void check_message(json& obj, const gp::Descriptor* d, const std::string& path, bool& changed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& key = it.key();
    const gp::FieldDescriptor* f = d->FindFieldByName(key);
    if (!f) f = d->FindFieldByCamelcaseName(key);
    if (!f) {
      std::vector<std::string> names;
      for (int i = 0; i < d->field_count(); ++i) names.push_back(d->field(i)->name());
      const std::string near = closest_name(key, names);
      throw SceneError(at(path, key) + ": no such field" +
                       (near.empty() ? "" : "; did you mean " + at(path, near) + "?") + " (" +
                       (path.empty() ? "a scene" : path) + " has " + list(names) + ")");
    }
    check_value(it.value(), f, at(path, key), changed);
  }
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const size_t dist = edit_distance(word, c);
    if (dist < best_d) best_d = dist, best = c;
  }
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  return best_d <= limit ? best : "";
}

std::string check_scene_json(const std::string& json_text) {
  // nested deeper than any scene: left to the protobuf parser's depth limit (the tree
  // walk and dump() below recurse)
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  for (char c : json_text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      max_depth = std::max(max_depth, ++depth);
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  if (max_depth > 32) return json_text;
  json tree = json::parse(json_text, nullptr, /*allow_exceptions=*/false);
  if (tree.is_discarded() || !tree.is_object()) return json_text;
  bool changed = false;
  check_message(tree, v1::Scene::descriptor(), "", changed);
  return changed ? tree.dump() : json_text;
}

}  // namespace magfilt::io
