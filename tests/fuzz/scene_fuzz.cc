// scene_fuzz.cc: libFuzzer harness over what magfilt-sim does with a scene file before it
// runs: JSON parsing with --set overrides (io/), the field checks, compile (placement,
// time scales, cut-offs), the estimate, the initial state and --explain.
//
// Input: the scene text, then optional --set arguments, each after a NUL byte:
//   {"domain": ...}\0process.pressure_pa=1e4\0stop.end_time_s=0.1
// Scenes whose particle count exceeds kMaxParticles (estimate_particle_count, before
// placement) are skipped: the fuzzer measures the input handling, not placing 1e6 spheres.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "io/scene_json.h"

namespace {

constexpr double kMaxParticles = 200;
constexpr double kMaxStateBytes = 64 << 20;
constexpr size_t kMaxSets = 8;
constexpr int64_t kSteps = 20;

struct NullSink : magfilt::RunSink {
  void on_sample(const magfilt::v1::Sample&) override {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t nul = input.find('\0', start);
    parts.push_back(input.substr(start, nul == std::string::npos ? nul : nul - start));
    if (nul == std::string::npos || parts.size() > kMaxSets) break;
    start = nul + 1;
  }
  const std::vector<std::string> sets(parts.begin() + 1, parts.end());

  magfilt::v1::Scene scene;
  try {
    scene = magfilt::io::scene_with_overrides(parts[0], sets);
  } catch (const magfilt::io::SceneError&) {
    return 0;  // a clear error for bad text: what magfilt-sim prints with exit code 2
  }
  if (!magfilt::check_scene_fields(scene).empty()) return 0;
  if (magfilt::estimate_particle_count(scene) > kMaxParticles) return -1;  // not in the corpus

  magfilt::Checked c = magfilt::check_and_compile(scene);
  if (!c.model) {
    if (c.errors.empty()) __builtin_trap();  // no model and no reason
    return 0;
  }
  const magfilt::ModelEstimate est = magfilt::estimate_model(*c.model);
  if (est.memory_bytes < kMaxStateBytes) {
    (void)magfilt::make_state(*c.model);
    // a few steps of the run on one thread: forces, integration and analysis of what
    // compile accepted (a failed run is a result, not a crash)
    magfilt::Model m = *c.model;
    m.max_steps = m.max_steps > 0 ? std::min<int64_t>(m.max_steps, kSteps) : kSteps;
    NullSink sink;
    (void)magfilt::run_compiled(scene, m, sink, {.jobs = 1, .cores = 1});
  }
  (void)magfilt::explain_scene(scene);
  return 0;
}
