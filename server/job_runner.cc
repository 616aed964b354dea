// job_runner.cc: worker threads, the store sink, job outcomes.
#include "server/job_runner.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include <pthread.h>

#include <spdlog/spdlog.h>

#include "core/model/compile.h"
#include "server/checkpoint_interval.h"
#include "server/job_threads.h"

namespace magfilt {
namespace {

// writes samples to the store in batches and hands each one to watchers at once; writes
// a checkpoint every checkpoint_every_s of wall time (longer for a scene whose checkpoint
// costs more than CheckpointInterval::kMaxShare of that) and at shutdown, with the samples
// taken before it in the same transaction.
class StoreSink : public RunSink {
 public:
  using Clock = std::chrono::steady_clock;
  StoreSink(JobStore& store, std::shared_ptr<JobChannel> ch, const std::atomic<bool>& cancel,
            const std::atomic<bool>& shutdown, double checkpoint_every_s)
      : store_(store),
        ch_(std::move(ch)),
        cancel_(cancel),
        shutdown_(shutdown),
        every_(checkpoint_every_s > 0 ? std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(checkpoint_every_s))
                                      : Clock::duration::zero()),
        interval_{std::max(0.0, checkpoint_every_s)},
        next_checkpoint_(Clock::now() + every_) {}

  void on_sample(const v1::Sample& sample) override {
    // seq is ours to assign: 1, 2, 3, ... without gaps whatever the core sends.
    v1::Sample s = sample;
    s.set_seq(++seq_);
    ch_->publish_sample(s);
    pending_.push_back(std::move(s));
    if (pending_.size() >= JobRunner::kBatchSamples ||
        std::chrono::duration<double>(Clock::now() - last_flush_).count() >=
            JobRunner::kBatchSeconds) {
      flush();
    }
  }

  // stored at once, so that a checkpoint taken later never runs ahead of the stored
  // snapshots (a resumed job keeps those up to its checkpoint's step)
  // snapshots (core/snapshot.h). The final one goes with the result (run_job), so that a
  // final state that does not fit fails as the result does.
  void on_snapshot(const v1::Snapshot& snapshot) override {
    if (snapshot.final()) {
      final_ = snapshot;
      return;
    }
    store_.put_snapshot(ch_->id(), snapshot);
  }
  const std::optional<v1::Snapshot>& final_snapshot() const { return final_; }

  // a shutdown stops the run once its checkpoint is taken: the run polls checkpoint_due()
  // before this, so a shutdown that arrives between the two polls gets its checkpoint after
  // the next step instead of none (and if no checkpoint comes, it stops after two more)
  bool cancel_requested() const override {
    if (cancel_.load()) return true;
    if (!shutdown_.load()) return false;
    return shutdown_checkpoint_ || ++shutdown_polls_ > 2;
  }

  // polled after every step: one clock read (tens of ns against a step of microseconds)
  bool checkpoint_due() override {
    if (cancel_.load()) return false;
    if (shutdown_.load()) {
      due_at_ = Clock::now();
      return !shutdown_checkpoint_;
    }
    if (every_ == Clock::duration::zero()) return false;
    due_at_ = Clock::now();
    return due_at_ >= next_checkpoint_;
  }

  void on_checkpoint(std::string&& bytes, const CheckpointMark& mark) override {
    // the core's seq and ours agree (both count samples from 1)
    const auto t0 = Clock::now();
    cost_.checkpoint_serialize_s += seconds(t0 - due_at_);
    cost_.checkpoint_bytes += double(bytes.size());
    store_.save_checkpoint(ch_->id(), pending_, {std::move(bytes), mark.step, mark.t_s, mark.seq});
    if (!pending_.empty()) ch_->mark_committed(pending_.back().seq());
    pending_.clear();
    last_flush_ = Clock::now();
    cost_.checkpoint_store_s += seconds(last_flush_ - t0);
    // the next one when this one's cost is at most CheckpointInterval::kMaxShare of the time
    next_checkpoint_ =
        last_flush_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                          interval_.after(seconds(last_flush_ - due_at_))));
    ++cost_.checkpoints;
    if (shutdown_.load()) {
      shutdown_checkpoint_ = true;
      spdlog::info("job {}: checkpoint at step {} (t = {:.6g} s) before shutdown, {:.3f} s",
                   ch_->id(), mark.step, mark.t_s,
                   std::chrono::duration<double>(last_flush_ - t0).count());
    } else {
      spdlog::debug("job {}: checkpoint at step {} (t = {:.6g} s)", ch_->id(), mark.step, mark.t_s);
    }
  }

  void on_resumed(const CheckpointMark& mark) override {
    seq_ = mark.seq;
    ch_->mark_committed(mark.seq);
    store_.mark_resumed(ch_->id(), mark.step, mark.t_s);
    spdlog::info("job {}: resumed from its checkpoint at step {} (t = {:.6g} s, sample {})",
                 ch_->id(), mark.step, mark.t_s, mark.seq);
  }

  void on_resume_rejected(const std::string& why) override {
    spdlog::warn("job {}: checkpoint not usable ({}); running from t = 0", ch_->id(), why);
    store_.drop_checkpoint(ch_->id());
    seq_ = 0;
  }

  void flush() {
    const auto t0 = Clock::now();
    if (!pending_.empty()) {
      store_.append_samples(ch_->id(), pending_);
      ch_->mark_committed(pending_.back().seq());
      pending_.clear();
      ++cost_.sample_batches;
    }
    last_flush_ = Clock::now();
    cost_.sample_store_s += seconds(last_flush_ - t0);
  }

  int64_t samples() const { return seq_; }

  // the wall time the job's worker spent on the service beside the run's own steps
  struct Cost {
    int sample_batches = 0;
    double sample_store_s = 0;  // sample batches into the store [s]
    int checkpoints = 0;
    double checkpoint_bytes = 0;        // all checkpoints together [bytes]
    double checkpoint_serialize_s = 0;  // the core writing the state into bytes [s]
    double checkpoint_store_s = 0;      // the bytes and their samples into the store [s]
  };
  const Cost& cost() const { return cost_; }

 private:
  JobStore& store_;
  std::shared_ptr<JobChannel> ch_;
  const std::atomic<bool>& cancel_;
  const std::atomic<bool>& shutdown_;
  std::vector<v1::Sample> pending_;
  int64_t seq_ = 0;
  Clock::time_point last_flush_ = Clock::now();
  const Clock::duration every_;
  const CheckpointInterval interval_;
  Clock::time_point next_checkpoint_;
  bool shutdown_checkpoint_ = false;
  mutable int shutdown_polls_ = 0;           // cancel polls since the shutdown without a checkpoint
  Clock::time_point due_at_ = Clock::now();  // when checkpoint_due() last read the clock
  Cost cost_;
  std::optional<v1::Snapshot> final_;
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
};

v1::JobState state_of(RunOutcome::Status s) {
  switch (s) {
    case RunOutcome::Status::kSucceeded:
      return v1::SUCCEEDED;
    case RunOutcome::Status::kCancelled:
      return v1::CANCELLED;
    case RunOutcome::Status::kFailed:
      break;
  }
  return v1::FAILED;
}

}  // namespace

JobRunner::JobRunner(JobStore& store, JobHub& hub, int workers, RunFn run,
                     double checkpoint_every_s, int cores)
    : store_(store),
      hub_(hub),
      workers_(std::max(1, workers)),
      cores_(std::max(0, cores)),
      run_(std::move(run)),
      checkpoint_every_s_(checkpoint_every_s) {}

JobRunner::~JobRunner() { shutdown(); }

void JobRunner::start() {
  std::lock_guard lk(mu_);
  for (int i = 0; i < workers_; ++i) threads_.emplace_back([this, i] { worker_loop(i); });
}

void JobRunner::enqueue(const std::string& id, std::shared_ptr<const Model> model,
                        double model_bytes) {
  hub_.open(id);
  {
    std::lock_guard lk(mu_);
    queue_.push_back(id);
    if (model && prepared_bytes_ + model_bytes <= kMaxPreparedBytes) {
      prepared_[id] = {std::move(model), model_bytes};
      prepared_bytes_ += model_bytes;
    }
  }
  cv_.notify_one();
}

JobRunner::CancelResult JobRunner::cancel(const std::string& id) {
  {
    std::unique_lock lk(mu_);
    auto it = std::find(queue_.begin(), queue_.end(), id);
    if (it != queue_.end()) {
      queue_.erase(it);
      if (auto p = prepared_.find(id); p != prepared_.end()) {
        prepared_bytes_ -= p->second.bytes;
        prepared_.erase(p);
      }
      lk.unlock();
      if (store_.cancel_if_queued(id, now_us())) {
        spdlog::info("job {}: cancelled while queued", id);
        publish_final(id);
      }
      return CancelResult::kDequeued;
    }
    auto rit = running_.find(id);
    if (rit == running_.end()) return CancelResult::kNotActive;
    rit->second->cancel = true;
  }
  // persisted so that a daemon killed now does not re-run the job on restart.
  store_.request_cancel(id);
  spdlog::info("job {}: cancel requested", id);
  return CancelResult::kSignalled;
}

void JobRunner::shutdown() {
  {
    std::lock_guard lk(mu_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    for (auto& [id, ctl] : running_) ctl->shutdown = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void JobRunner::worker_loop(int index) {
  // named, so that per-thread cpu time (/proc/PID/task/*/comm, top -H, perf) tells the
  // runs apart from the daemon's service threads
  pthread_setname_np(pthread_self(), ("job-worker-" + std::to_string(index % 1000)).c_str());
  spdlog::debug("worker {} started", index);
  while (true) {
    std::string id;
    auto ctl = std::make_shared<Control>();
    {
      std::unique_lock lk(mu_);
      cv_.wait(lk, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) break;
      id = queue_.front();
      queue_.pop_front();
      running_[id] = ctl;
    }
    try {
      run_job(id, ctl);
    } catch (const std::exception& e) {
      // a store failure outside the run (marking it RUNNING): the row stays as it was and
      // the job runs at the next start; its watchers are told to reconnect.
      spdlog::error("job {}: {}; it runs again at the next start", id, e.what());
      if (auto ch = hub_.find(id)) ch->close();
      hub_.erase(id);
    } catch (...) {
      spdlog::error("job {}: unknown exception", id);
      if (auto ch = hub_.find(id)) ch->close();
      hub_.erase(id);
    }
    std::lock_guard lk(mu_);
    running_.erase(id);
  }
  spdlog::debug("worker {} stopped", index);
}

void JobRunner::publish_final(const std::string& id, const std::optional<v1::Job>& unsaved) {
  auto ch = hub_.find(id);
  if (ch) {
    std::optional<v1::Job> job = unsaved;
    if (!job) {
      try {
        job = store_.get_job(id, {.scene = false, .result = true, .latest = true});
      } catch (const std::exception& e) {
        spdlog::error("job {}: cannot read its final state: {}", id, e.what());
      }
    }
    if (job) {
      ch->publish_job(*job, /*final=*/true);
    } else {
      ch->close();
    }
  }
  hub_.erase(id);
}

void JobRunner::run_job(const std::string& id, const std::shared_ptr<Control>& ctl) {
  std::shared_ptr<const Model> model;
  {
    std::lock_guard lk(mu_);
    if (auto p = prepared_.find(id); p != prepared_.end()) {
      model = std::move(p->second.model);
      prepared_bytes_ -= p->second.bytes;
      prepared_.erase(p);
    }
  }
  auto ch = hub_.open(id);
  // lost the race against a cancel or a delete: nothing to run.
  if (!store_.mark_running(id, now_us())) {
    spdlog::info("job {}: no longer queued, skipped", id);
    hub_.erase(id);
    return;
  }
  auto job = store_.get_job(id, {.scene = true, .result = false, .latest = false});
  if (!job) return;
  int running = 1;
  {
    std::lock_guard lk(mu_);
    running = int(running_.size());
  }
  const auto& num = job->scene().numerics();
  RunOptions opts = job_run_options(num.threads_fixed(), workers_, running, cores_);
  const int threads = job_threads(num.threads(), opts);
  const auto& parts = job->scene().particles();
  spdlog::info(
      "job {}: running ({}, end {} s) on {} thread(s) (numerics.threads {}{}, {} of {} "
      "workers busy)",
      id,
      parts.explicit__size() > 0 ? std::to_string(parts.explicit__size()) + " listed particles"
      : parts.count() > 0        ? std::to_string(parts.count()) + " particles requested"
                                 : "particles from the solids volume fraction",
      job->scene().stop().end_time_s(), threads, num.threads(),
      num.threads_fixed() ? ", fixed: a share of cores / workers" : "", running, workers_);
  ch->publish_job(*job, false);

  StoreSink sink(store_, ch, ctl->cancel, ctl->shutdown, checkpoint_every_s_);
  RunOutcome out;
  try {
    // an earlier run's checkpoint: the core goes on from it (samples beyond it were dropped)
    const std::optional<JobStore::Checkpoint> ck = run_ ? std::nullopt : store_.checkpoint(id);
    // jobs x threads within the cores (job_threads.h)
    if (ck) opts.resume = ck->bytes;
    if (run_) {
      out = run_(job->scene(), sink);
    } else if (model) {
      out = run_compiled(job->scene(), *model, sink, opts);
    } else {
      out = run_scene(job->scene(), sink, opts);
    }
  } catch (const db::DbError& e) {
    // the sink could not store samples (disk full, database read-only): this job fails,
    // the daemon and the other jobs go on.
    out = RunOutcome{};
    out.status = RunOutcome::Status::kFailed;
    out.error = std::string("storage error while the job ran: ") + e.what();
  } catch (const std::exception& e) {
    out = RunOutcome{};
    out.status = RunOutcome::Status::kFailed;
    out.error = std::string("internal error in the core: ") + e.what();
  } catch (...) {
    out = RunOutcome{};
    out.status = RunOutcome::Status::kFailed;
    out.error = "internal error in the core (unknown exception)";
  }
  try {
    sink.flush();
  } catch (const std::exception& e) {
    if (out.status != RunOutcome::Status::kFailed) {
      out.status = RunOutcome::Status::kFailed;
      out.error = std::string("storage error while storing the last samples: ") + e.what();
    }
  }

  // interrupted by shutdown (not by the user): back to the queue for the next start.
  if (out.status == RunOutcome::Status::kCancelled && ctl->shutdown && !ctl->cancel) {
    if (store_.requeue(id)) {
      spdlog::info("job {}: interrupted by shutdown, re-queued", id);
      ch->close();
      hub_.erase(id);
      return;
    }
  }
  v1::JobState state = state_of(out.status);
  const v1::Result* result = out.status == RunOutcome::Status::kSucceeded ? &out.result : nullptr;
  std::optional<v1::Job> unsaved;
  const auto t_store = std::chrono::steady_clock::now();
  try {
    if (sink.final_snapshot()) store_.put_snapshot(id, *sink.final_snapshot());
    store_.finish_job(id, state, out.error, result, out.particles, now_us());
  } catch (const std::exception& e) {
    // the result did not fit (disk full) or cannot be written: the job FAILS with the
    // reason, stored without its result and particles if that much still goes in.
    state = v1::FAILED;
    out.error = std::string("storage error while storing the result (") +
                std::to_string(out.particles.size()) + " particles): " + e.what();
    try {
      store_.finish_job(id, state, out.error, nullptr, {}, now_us());
    } catch (const std::exception& e2) {
      // nothing can be written: watchers still learn the outcome; the row stays RUNNING
      // and the job is re-queued at the next start.
      spdlog::error(
          "job {}: cannot record its failure either ({}); it re-runs at the next "
          "start",
          id, e2.what());
      unsaved = job;
      unsaved->clear_scene();
      unsaved->set_state(v1::FAILED);
      unsaved->set_error(out.error);
    }
  }
  if (state == v1::FAILED) {
    spdlog::warn("job {}: FAILED after {} samples: {}", id, sink.samples(), out.error);
  } else {
    spdlog::info("job {}: {} after {} samples ({} s simulated; this run computed steps {} to {})",
                 id, v1::JobState_Name(state), sink.samples(), out.result.t_end_s(), out.start_step,
                 out.result.steps());
  }
  const auto& c = sink.cost();
  spdlog::info(
      "job {}: the worker beside the run: {} sample batches stored in {:.4f} s, {} checkpoints "
      "({:.0f} kB each) serialised in {:.4f} s and stored in {:.4f} s, the result and {} "
      "particles stored in {:.4f} s",
      id, c.sample_batches, c.sample_store_s, c.checkpoints,
      c.checkpoints > 0 ? c.checkpoint_bytes / c.checkpoints / 1e3 : 0.0, c.checkpoint_serialize_s,
      c.checkpoint_store_s, out.particles.size(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_store).count());
  publish_final(id, unsaved);
}

}  // namespace magfilt
