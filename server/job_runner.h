// job_runner.h: the worker pool. Jobs are queued by id; a worker marks the job RUNNING,
// runs the core (run_scene) with a sink that batches samples into the store and fans
// them out through the job's hub channel, then stores the outcome.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/api.h"
#include "server/job_executor.h"
#include "server/job_hub.h"
#include "server/job_store.h"

namespace magfilt {

struct Model;

// the core's run function, replaceable only to make failure paths testable (empty: the
// core, given the model compiled at submission when there is one).
using RunFn = std::function<RunOutcome(const v1::Scene&, RunSink&)>;

// the local executor (job_executor.h).
class JobRunner : public JobExecutor {
 public:
  // checkpoint_every_s: wall time between checkpoints of a running job (0: only at
  // shutdown); a job re-queued by a restart goes on from its last one. cores: the cores
  // the jobs share (0: the machine's), split between them as job_threads.h says.
  JobRunner(JobStore& store, JobHub& hub, int workers, RunFn run,
            double checkpoint_every_s = kDefaultCheckpointEveryS, int cores = 0);
  static constexpr double kDefaultCheckpointEveryS = 60;
  ~JobRunner() override;

  std::string name() const override { return "local"; }
  void start() override;
  // the job's row is committed as QUEUED; opens its channel and queues it. model: the
  // scene compiled at submission, run as it is instead of compiling the scene again
  // (kept while the models held stay under kMaxPreparedBytes, else dropped).
  void enqueue(const std::string& id, std::shared_ptr<const Model> model = nullptr,
               double model_bytes = 0) override;
  // compiled models held for queued jobs, at most [bytes].
  static constexpr double kMaxPreparedBytes = 512.0 * 1024 * 1024;

  // a queued job is CANCELLED at once; a running one is told to stop (the core polls
  // RunSink::cancel_requested between steps).
  CancelResult cancel(const std::string& id) override;

  // stops the workers: running jobs write a checkpoint, stop and go back to QUEUED.
  void shutdown() override;

  // sample batching of the store sink.
  static constexpr size_t kBatchSamples = 64;
  static constexpr double kBatchSeconds = 0.5;

 private:
  struct Control {
    std::atomic<bool> cancel{false};
    std::atomic<bool> shutdown{false};
  };
  void worker_loop(int index);
  void run_job(const std::string& id, const std::shared_ptr<Control>& ctl);
  // the final job to watchers: as stored, or `unsaved` when it could not be stored.
  void publish_final(const std::string& id, const std::optional<v1::Job>& unsaved = {});

  JobStore& store_;
  JobHub& hub_;
  int workers_;
  int cores_;
  RunFn run_;
  double checkpoint_every_s_;

  std::mutex mu_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::deque<std::string> queue_;
  std::map<std::string, std::shared_ptr<Control>> running_;
  struct Prepared {
    std::shared_ptr<const Model> model;
    double bytes = 0;
  };
  std::map<std::string, Prepared> prepared_;
  double prepared_bytes_ = 0;
  std::vector<std::thread> threads_;
};

}  // namespace magfilt
