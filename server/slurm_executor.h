// slurm_executor.h: runs each job as a Slurm job (`sbatch` of `magfilt-sim SCENE --out
// DIR` in a work directory the nodes share) and each study as one `sbatch --array`. One
// poller thread (never a gRPC thread) submits, asks squeue / scontrol for states, tails
// each job's samples.csv into the store and the job's hub channel (so WatchJob is live),
// and imports result.json and particles.csv when the job ends. The store keeps the Slurm
// ids: a restarted daemon re-attaches to them and resumes importing after the store's
// last sample (slurm_import.h), never submitting a job twice.
//
// State mapping (squeue %T, else scontrol's JobState once the job left the queue):
//   PENDING, CONFIGURING, REQUEUED, SUSPENDED ... -> QUEUED (as before)
//   RUNNING, COMPLETING                          -> RUNNING (node from NodeList)
//   COMPLETED with exit status 0 and result.json  -> SUCCEEDED
//   CANCELLED after `magfilt cancel`              -> CANCELLED
//   anything else (FAILED, TIMEOUT, NODE_FAIL, OUT_OF_MEMORY, CANCELLED from outside,
//   PREEMPTED, BOOT_FAIL, DEADLINE)               -> FAILED with Slurm's state and reason
//                                                    and magfilt-sim's last error line.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "server/job_executor.h"
#include "server/job_hub.h"
#include "server/job_store.h"
#include "server/slurm_import.h"

namespace magfilt {

struct SlurmOptions {
  // the work directory on a path every node sees (jobs/<id>/, studies/<id>/ under it).
  std::string workdir;
  // magfilt-sim as the nodes run it; empty: the magfilt-sim beside this magfiltd.
  std::string sim_path;
  // sbatch --partition / --account ("" to leave Slurm's default).
  std::string partition, account;
  // further sbatch options, each one argument, e.g. "--qos=normal".
  std::vector<std::string> sbatch_args;
  // at most this many tasks of one study's array run at once (sbatch --array=0-N%T);
  // 0: no throttle.
  int array_throttle = 0;
  // seconds between polls of squeue and the samples files.
  double poll_s = 2;
  // --time: time_factor x (estimated particle-steps x particle_step_s / threads), at
  // least time_min_minutes. particle_step_s: measured cost of one particle-step on one
  // thread (docs/scaling.md).
  double time_factor = 4;
  int time_min_minutes = 10;
  double particle_step_s = 2e-6;
};

class SlurmExecutor : public JobExecutor {
 public:
  SlurmExecutor(JobStore& store, JobHub& hub, SlurmOptions opts);
  ~SlurmExecutor() override;

  std::string name() const override { return "slurm"; }
  // re-attaches to the store's active Slurm jobs, then starts the poller thread.
  void start() override;
  void enqueue(const std::string& id, std::shared_ptr<const Model> model = nullptr,
               double model_bytes = 0) override;
  void enqueue_study(const std::string& study_id, const std::vector<std::string>& ids) override;
  CancelResult cancel(const std::string& id) override;
  // stops the poller; Slurm jobs go on and the next daemon re-attaches.
  void shutdown() override;

  // the store's active Slurm jobs taken up (start() calls it; tests call it directly).
  void attach();
  // one round: submissions, scancels, states, sample import, endings (the poller thread
  // calls it every poll_s; tests call it directly instead of start()).
  void poll_once();

  // the --time value for a job [minutes].
  int time_limit_minutes(double particle_steps, int threads) const;

 private:
  struct Pending {
    std::string study_id;  // "" for a single job
    std::vector<std::string> ids;
    int threads = 1;
    double particle_steps = -1;  // < 0: estimate when submitting
  };
  void submit(Pending p);
  void fail_unsubmitted(const std::vector<std::string>& ids, const std::string& why);
  void update_states();
  void finish(TrackedJob& t);
  void publish(const std::string& id, bool final);
  void loop();

  JobStore& store_;
  JobHub& hub_;
  SlurmOptions opts_;

  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool wake_ = false;
  std::vector<Pending> pending_;
  std::set<std::string> cancels_;  // ids whose scancel is due
  std::set<std::string> active_;   // tracked ids (for cancel())
  // the poller's own (only it touches them).
  std::map<std::string, TrackedJob> tracked_;
  bool squeue_down_ = false;
  std::thread thread_;
};

}  // namespace magfilt
