// set_override.h: one --set PATH=VALUE argument, parsed and applied to a JSON object tree.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace magfilt::io {

// path split at '.'; value_json is the value as JSON text: a number or bool as written
// (re-emitted), anything else as a JSON string.
struct SetOverride {
  std::vector<std::string> path;
  std::string value_json;
};

// the longest --set value accepted [bytes]: no scene text field needs more.
inline constexpr size_t kMaxSetValueBytes = 64 * 1024;

// parses "process.pressure_pa=1.6e5"; throws SceneError on a missing '=', an empty
// segment, text that is not UTF-8 or a value over kMaxSetValueBytes.
SetOverride parse_set(const std::string& arg);

// the JSON object text `tree_json` with the value set at the path (compact JSON out),
// objects created as needed; a numeric segment indexes an existing array. Throws
// SceneError when the path runs through a non-object or an index is out of range.
std::string apply_set(std::string_view tree_json, const SetOverride& set);

}  // namespace magfilt::io
