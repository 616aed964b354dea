// test_util.h: temporary directories and tiny scenes for the service tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <google/protobuf/util/time_util.h>

#include "magfilt/v1/job.pb.h"
#include "magfilt/v1/scene.pb.h"
#include "server/job_store.h"

namespace magfilt {

// a QUEUED-to-be job as JobStore::insert_job takes it, created now.
inline v1::Job new_job(const std::string& id) {
  v1::Job j;
  j.set_id(id);
  j.set_display_name("job " + id);
  j.set_scene_hash("h-" + id);
  j.set_code_version("test");
  *j.mutable_create_time() = google::protobuf::util::TimeUtil::MicrosecondsToTimestamp(now_us());
  return j;
}

// a fresh directory under $TMPDIR, removed with its contents at scope end.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "magfilt-test-XXXXXX").string();
    char* p = mkdtemp(tmpl.data());
    if (!p) throw std::runtime_error("mkdtemp failed");
    path_ = p;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// a small valid scene the core runs in well under a second (count particles, settling
// under gravity and drag onto the filter medium with a constant-pressure flow).
v1::Scene tiny_scene(int count = 30, double end_time_s = 0.02);

// the same scene made to run for a long time (for cancel and restart tests).
v1::Scene long_scene();

}  // namespace magfilt
