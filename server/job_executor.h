// job_executor.h: where the daemon's jobs run. The job life cycle (QUEUED -> RUNNING ->
// SUCCEEDED | FAILED | CANCELLED), the store and the gRPC API are the same for every
// executor; an executor takes jobs whose rows are committed QUEUED, runs them somewhere,
// writes their samples and outcome to the store and publishes them on the job's hub
// channel (so that WatchJob is live whatever runs the job).
//   local: the daemon's worker pool (job_runner.h);
//   slurm: one sbatch per job, one sbatch --array per study (slurm_executor.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace magfilt {

struct Model;

class JobExecutor {
 public:
  virtual ~JobExecutor() = default;

  // "local" or "slurm": stored as the executor of the jobs it takes (Job.executor).
  virtual std::string name() const = 0;

  // begins running what was enqueued (and, for executors whose jobs outlive the daemon,
  // re-attaches to the jobs a previous daemon left active).
  virtual void start() = 0;

  // the job's row is committed as QUEUED. model: the scene compiled at submission (may be
  // null; model_bytes its estimated size).
  virtual void enqueue(const std::string& id, std::shared_ptr<const Model> model = nullptr,
                       double model_bytes = 0) = 0;

  // the jobs of one study, rows committed QUEUED, in combination order. The default runs
  // them as separate jobs; Slurm submits them as one job array.
  virtual void enqueue_study(const std::string& study_id, const std::vector<std::string>& ids) {
    (void)study_id;
    for (const auto& id : ids) enqueue(id);
  }

  enum class CancelResult { kDequeued, kSignalled, kNotActive };
  // a job not yet started anywhere is CANCELLED at once (kDequeued); a running one is told
  // to stop (kSignalled) and reaches CANCELLED when it has.
  virtual CancelResult cancel(const std::string& id) = 0;

  // stops taking work. Local jobs go back to QUEUED; Slurm jobs keep running and are
  // re-attached by the next daemon.
  virtual void shutdown() = 0;
};

}  // namespace magfilt
