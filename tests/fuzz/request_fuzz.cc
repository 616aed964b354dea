// request_fuzz.cc: libFuzzer harness over a CreateJob request as magfiltd receives it: the
// protobuf wire format (what gRPC hands the service; unlike JSON it carries unknown enum
// numbers, NaN payloads and any bytes in strings), then the checks and compile the service
// runs at submission: display_name, the scene's field checks, the particle estimate before
// placement, compile and the model's estimate (server/job_service.cc).
//
// Seeds: `magfilt_request_fuzz --write-seeds OUT_DIR SCENE.json...` writes each scene as a
// binary CreateJobRequest (tools/fuzz.sh does this before fuzzing).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <google/protobuf/stubs/logging.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "core/utf8.h"
#include "io/scene_json.h"
#include "magfilt/v1/service.pb.h"

namespace {

constexpr double kMaxParticles = 200;
constexpr double kMaxStateBytes = 64 << 20;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  // protobuf logs every string that is not UTF-8 (most inputs): quiet, the run is faster
  google::protobuf::SetLogHandler(
      [](google::protobuf::LogLevel, const char*, int, const std::string&) {});
  if (*argc < 3 || std::string((*argv)[1]) != "--write-seeds") return 0;
  const std::string out = (*argv)[2];
  for (int i = 3; i < *argc; ++i) {
    magfilt::v1::CreateJobRequest req;
    *req.mutable_scene() = magfilt::io::load_scene_file((*argv)[i], {});
    req.set_display_name("seed " + std::to_string(i));
    std::ofstream(out + "/request-" + std::to_string(i), std::ios::binary)
        << req.SerializeAsString();
  }
  std::exit(0);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  magfilt::v1::CreateJobRequest req;
  if (!req.ParseFromArray(data, int(size))) return 0;  // gRPC refuses it (INTERNAL)
  if (!magfilt::utf8_problem(req.display_name()).empty()) return 0;
  (void)magfilt::utf8_length(req.display_name());
  const magfilt::v1::Scene& scene = req.scene();
  if (!magfilt::check_scene_fields(scene).empty()) return 0;
  if (magfilt::estimate_particle_count(scene) > kMaxParticles) return -1;
  magfilt::Checked c = magfilt::check_and_compile(scene);
  if (!c.model) {
    if (c.errors.empty()) __builtin_trap();  // no model and no reason
    return 0;
  }
  const magfilt::ModelEstimate est = magfilt::estimate_model(*c.model);
  if (est.memory_bytes < kMaxStateBytes) (void)magfilt::make_state(*c.model);
  (void)magfilt::explain_scene(scene);
  return 0;
}
