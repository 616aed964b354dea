// slurm_import.h: what the Slurm executor reads back from a job's directory and from
// Slurm: the samples file tailed as it grows (only complete lines; a half-written last
// line waits for the next poll), the end files, and squeue / scontrol lines.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magfilt/v1/job.pb.h"
#include "server/job_hub.h"

namespace magfilt {

// one job the executor follows.
struct TrackedJob {
  std::string id;
  std::string slurm_id;  // "123" or "123_4"
  std::string dir;       // its directory (scene.json, samples.csv, result.json, ...)
  v1::JobState state = v1::QUEUED;
  std::string node;
  // the store holds samples 1..imported_seq; the file has been read up to offset bytes.
  int64_t imported_seq = 0;
  uint64_t offset = 0;
  bool cancel_requested = false;
  bool scancel_sent = false;
  // Slurm no longer lists the job: its final state from scontrol ("" when Slurm has
  // forgotten it) and the reason.
  bool ended = false;
  std::string slurm_state, slurm_reason, exit_code;
  int unknown_polls = 0;
  std::shared_ptr<JobChannel> ch;
};

// the complete sample lines of DIR/samples.csv past t.offset with seq > t.imported_seq
// (advances t.offset past them; a line that does not parse is skipped with a warning).
std::vector<v1::Sample> read_new_samples(TrackedJob& t);

// one squeue -o '%i|%T|%N|%r' line.
struct SqueueLine {
  std::string slurm_id, state, node, reason;
};
std::vector<SqueueLine> parse_squeue(const std::string& out);

// `scontrol -o show job` fields: JobState, Reason, ExitCode, NodeList ("" when absent).
struct ScontrolJob {
  std::string state, reason, exit_code, node;
};
ScontrolJob parse_scontrol(const std::string& out);

// squeue states that mean the job has not started (QUEUED) or runs (RUNNING); any other
// listed state keeps the job as it is.
bool slurm_pending(const std::string& state);
bool slurm_running(const std::string& state);

// the job's end read from its directory: the exit status magfilt-sim's wrapper wrote
// (nullopt when it wrote none), its last "magfilt-sim: ..." error line.
std::optional<int> read_exit_status(const std::string& dir);
std::string read_sim_error(const std::string& dir);

// result.json and particles.csv; false with *why when they are missing or do not parse.
bool read_result(const std::string& dir, v1::Result* result, std::vector<v1::Particle>* particles,
                 std::string* why);

}  // namespace magfilt
