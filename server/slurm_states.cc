// slurm_states.cc: the Slurm executor's view of its jobs' states (squeue, then scontrol
// for the ones that left the queue) and how a job that ended is stored.
#include <spdlog/spdlog.h>

#include "server/slurm_executor.h"
#include "server/subprocess.h"

namespace magfilt {

void SlurmExecutor::update_states() {
  // every job of this user, array tasks one per line (-r): one call per round.
  auto r = run_command({"squeue", "--me", "-h", "-r", "-o", "%i|%T|%N|%r"}, 30);
  if (!r.ok()) {
    // the controller may be restarting: states stay as they were, samples still flow.
    if (!squeue_down_) {
      spdlog::warn("slurm executor: squeue failed ({}); job states unchanged until it answers",
                   r.reason());
    }
    squeue_down_ = true;
    return;
  }
  if (squeue_down_) spdlog::info("slurm executor: squeue answers again");
  squeue_down_ = false;
  std::map<std::string, SqueueLine> listed;
  for (auto& l : parse_squeue(r.out)) listed[l.slurm_id] = l;
  for (auto& [id, t] : tracked_) {
    if (t.ended) continue;
    auto it = listed.find(t.slurm_id);
    if (it != listed.end()) {
      t.unknown_polls = 0;
      const auto& l = it->second;
      if (slurm_running(l.state)) {
        if (t.state == v1::QUEUED && store_.mark_started(id, now_us(), l.node)) {
          t.state = v1::RUNNING;
          t.node = l.node;
          spdlog::info("job {}: RUNNING as Slurm job {} on {}", id, t.slurm_id, l.node);
          publish(id, false);
        } else if (!l.node.empty() && l.node != t.node) {
          t.node = l.node;
          store_.set_node(id, l.node);
        }
      }
      continue;
    }
    // no longer queued or running: ended (scontrol remembers it for MinJobAge).
    auto sc = run_command({"scontrol", "-o", "show", "job", t.slurm_id}, 30);
    if (sc.ok()) {
      auto j = parse_scontrol(sc.out);
      if (slurm_pending(j.state) || slurm_running(j.state) || j.state.empty()) continue;
      t.ended = true;
      t.slurm_state = j.state;
      t.slurm_reason = j.reason;
      t.exit_code = j.exit_code;
      if (t.node.empty()) t.node = j.node;
      continue;
    }
    // Slurm has forgotten it (it ended while the daemon was down long ago): the
    // directory tells; a job that left nothing ends after a few rounds.
    if (read_exit_status(t.dir) || ++t.unknown_polls >= 3) t.ended = true;
  }
}

void SlurmExecutor::finish(TrackedJob& t) {
  auto status = read_exit_status(t.dir);
  bool by_user = t.cancel_requested || store_.cancel_requested(t.id);
  if (t.state == v1::QUEUED && status) store_.mark_started(t.id, now_us(), t.node);
  const bool completed = t.slurm_state.empty() || t.slurm_state == "COMPLETED";
  v1::Result result;
  std::vector<v1::Particle> particles;
  std::string why;
  v1::JobState state = v1::FAILED;
  std::string error;
  if (status && *status == 0 && completed && read_result(t.dir, &result, &particles, &why)) {
    state = v1::SUCCEEDED;
  } else if (by_user) {
    state = v1::CANCELLED;
  } else {
    error = "Slurm job " + t.slurm_id + " ended " +
            (t.slurm_state.empty() ? std::string("(Slurm no longer knows it)") : t.slurm_state);
    if (!t.slurm_reason.empty() && t.slurm_reason != "None") error += " (" + t.slurm_reason + ")";
    if (t.slurm_state == "CANCELLED") error += ", cancelled outside magfilt (scancel)";
    if (t.slurm_state == "TIMEOUT") error += ", over its --time limit";
    if (t.slurm_state == "OUT_OF_MEMORY") error += ", over its memory limit";
    if (t.slurm_state == "NODE_FAIL") error += ", its node failed";
    if (!t.exit_code.empty() && t.exit_code != "0:0") error += ", exit code " + t.exit_code;
    if (!t.node.empty()) error += " on " + t.node;
    std::string sim = read_sim_error(t.dir);
    if (!sim.empty()) {
      error += ": " + sim;
    } else if (status && *status == 0 && !why.empty()) {
      error += ": " + why;
    } else if (!status) {
      error += ": magfilt-sim left no exit status";
    }
  }
  store_.finish_job(t.id, state, error, state == v1::SUCCEEDED ? &result : nullptr, particles,
                    now_us());
  if (state == v1::FAILED) {
    spdlog::warn("job {}: FAILED after {} samples: {}", t.id, t.imported_seq, error);
  } else {
    spdlog::info("job {}: {} after {} samples (Slurm job {}{})", t.id, v1::JobState_Name(state),
                 t.imported_seq, t.slurm_id, t.slurm_state.empty() ? "" : " " + t.slurm_state);
  }
  publish(t.id, true);
}

}  // namespace magfilt
