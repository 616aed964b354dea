// scene_check.h: helpful errors for scene JSON before the protobuf parser sees it: an
// unknown field names its path, the closest field ("did you mean ...?") and the fields
// the message has; enum values match in any case ("abm3" -> "ABM3"), and an unknown one
// lists the valid values. Driven by the message descriptors, so it follows the proto.
#pragma once

#include <string>
#include <vector>

namespace magfilt::io {

// returns the JSON text with enum names in their canonical case; throws SceneError naming
// the first unknown field or enum value. Text that is not JSON is returned unchanged (the
// protobuf parser reports it).
std::string check_scene_json(const std::string& json_text);

// the closest of `candidates` to `word` by edit distance, or "" when none is close
// (distance above a third of the word's length, and above 2).
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace magfilt::io
