// scene_json.h: scene files and --set overrides -> v1::Scene (protobuf JSON mapping).
// Shared by magfilt, magfilt-sim, magfiltd and the benchmarks; no JSON library in this header.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "magfilt/v1/scene.pb.h"

namespace magfilt::io {

// bad scene text, bad --set argument or unreadable file (the CLI maps it to exit code 2).
class SceneError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// the largest scene text accepted [bytes]: magfiltd's default message limit (64 MiB), which
// an explicit list of ~500k particles fills.
inline constexpr size_t kMaxSceneBytes = 64u << 20;

// protobuf JSON mapping -> Scene, unknown fields rejected. Throws SceneError.
v1::Scene scene_from_json(const std::string& json_text);

// scene text plus --set overrides -> Scene. The text is parsed as a Scene first (so
// unknown fields in the file are named), re-emitted with proto field names, the overrides
// are applied to that tree, and the result is parsed again (unknown --set paths rejected).
v1::Scene scene_with_overrides(const std::string& json_text, const std::vector<std::string>& sets);

// reads the file and calls scene_with_overrides. Throws SceneError.
v1::Scene load_scene_file(const std::string& path, const std::vector<std::string>& sets);

// reads a whole file of at most kMaxSceneBytes; throws SceneError naming the path when it
// cannot or the file is larger.
std::string read_file(const std::string& path);

}  // namespace magfilt::io
