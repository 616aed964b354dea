// slurm_executor.cc: submission (sbatch, sbatch --array), cancel (scancel), the poll
// round and job endings. Directory files are read in slurm_import.cc.
#include "server/slurm_executor.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "io/proto_json.h"
#include "server/subprocess.h"

namespace magfilt {
namespace fs = std::filesystem;
namespace {

std::string sim_beside_daemon() {
  std::error_code ec;
  auto self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("magfilt-sim") : (self.parent_path() / "magfilt-sim").string();
}

// single quotes for bash, in the scripts we write.
std::string q(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

SlurmExecutor::SlurmExecutor(JobStore& store, JobHub& hub, SlurmOptions opts)
    : store_(store), hub_(hub), opts_(std::move(opts)) {
  if (opts_.workdir.empty()) throw std::runtime_error("--executor slurm needs --slurm-workdir");
  if (opts_.sim_path.empty()) opts_.sim_path = sim_beside_daemon();
  opts_.workdir = fs::absolute(opts_.workdir).lexically_normal().string();
  fs::create_directories(opts_.workdir + "/jobs");
  fs::create_directories(opts_.workdir + "/studies");
}

SlurmExecutor::~SlurmExecutor() { shutdown(); }

int SlurmExecutor::time_limit_minutes(double particle_steps, int threads) const {
  double s = opts_.time_factor * particle_steps * opts_.particle_step_s / std::max(1, threads);
  return std::max(opts_.time_min_minutes, int(std::ceil(s / 60.0)));
}

void SlurmExecutor::start() {
  attach();
  thread_ = std::thread([this] { loop(); });
  spdlog::info("slurm executor: work directory {}, magfilt-sim {}, poll every {} s", opts_.workdir,
               opts_.sim_path, opts_.poll_s);
}

void SlurmExecutor::attach() {
  std::map<std::string, Pending> unsubmitted;  // by study ("" + id for single jobs)
  for (const auto& job : store_.active_jobs("slurm")) {
    if (job.slurm_job_id().empty()) {
      // accepted but not yet handed to Slurm when the last daemon stopped.
      auto& p = unsubmitted[job.study_id().empty() ? "job " + job.id() : job.study_id()];
      p.study_id = job.study_id();
      p.ids.push_back(job.id());
      hub_.open(job.id());
      continue;
    }
    TrackedJob t;
    t.id = job.id();
    t.slurm_id = job.slurm_job_id();
    t.dir = opts_.workdir + "/jobs/" + job.id();
    t.state = job.state();
    t.node = job.node();
    t.imported_seq = store_.max_seq(job.id());
    t.cancel_requested = store_.cancel_requested(job.id());
    t.ch = hub_.open(job.id());
    spdlog::info("job {}: re-attached to Slurm job {} ({}, {} samples stored)", t.id, t.slurm_id,
                 v1::JobState_Name(t.state), t.imported_seq);
    std::lock_guard lk(mu_);
    active_.insert(t.id);
    if (t.cancel_requested) cancels_.insert(t.id);
    tracked_.emplace(t.id, std::move(t));
  }
  std::lock_guard lk(mu_);
  for (auto& [k, p] : unsubmitted) pending_.push_back(std::move(p));
}

void SlurmExecutor::enqueue(const std::string& id, std::shared_ptr<const Model> model, double) {
  hub_.open(id);
  Pending p;
  p.ids = {id};
  if (model) {
    auto est = estimate_model(*model);
    p.particle_steps = est.particle_steps;
  }
  {
    std::lock_guard lk(mu_);
    pending_.push_back(std::move(p));
    wake_ = true;
  }
  cv_.notify_one();
}

void SlurmExecutor::enqueue_study(const std::string& study_id,
                                  const std::vector<std::string>& ids) {
  for (const auto& id : ids) hub_.open(id);
  Pending p;
  p.study_id = study_id;
  p.ids = ids;
  {
    std::lock_guard lk(mu_);
    pending_.push_back(std::move(p));
    wake_ = true;
  }
  cv_.notify_one();
}

JobExecutor::CancelResult SlurmExecutor::cancel(const std::string& id) {
  {
    std::unique_lock lk(mu_);
    for (auto& p : pending_) {
      auto it = std::find(p.ids.begin(), p.ids.end(), id);
      if (it == p.ids.end()) continue;
      p.ids.erase(it);
      lk.unlock();
      if (store_.cancel_if_queued(id, now_us())) {
        spdlog::info("job {}: cancelled before it reached Slurm", id);
        publish(id, true);
      }
      return CancelResult::kDequeued;
    }
    if (!active_.count(id)) return CancelResult::kNotActive;
    cancels_.insert(id);
    wake_ = true;
  }
  // persisted first: a daemon killed before the scancel sends it after the restart.
  store_.request_cancel_active(id);
  cv_.notify_one();
  return CancelResult::kSignalled;
}

void SlurmExecutor::shutdown() {
  {
    std::lock_guard lk(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void SlurmExecutor::loop() {
  while (true) {
    try {
      poll_once();
    } catch (const std::exception& e) {
      // a store error (disk full): the jobs stay as they are; the next round retries.
      spdlog::error("slurm executor: {}; retrying in {} s", e.what(), opts_.poll_s);
    }
    std::unique_lock lk(mu_);
    // woken early by a submission or a cancel; a scancel to retry waits for the next round.
    cv_.wait_for(lk, std::chrono::milliseconds(int64_t(opts_.poll_s * 1000)),
                 [&] { return stopping_ || wake_; });
    wake_ = false;
    if (stopping_) break;
  }
}

void SlurmExecutor::publish(const std::string& id, bool final) {
  auto ch = hub_.find(id);
  if (!ch) return;
  auto job = store_.get_job(id, {.scene = false, .result = true, .latest = true});
  if (job) ch->publish_job(*job, final);
  if (final) {
    if (!job) ch->close();
    hub_.erase(id);
  }
}

void SlurmExecutor::fail_unsubmitted(const std::vector<std::string>& ids, const std::string& why) {
  for (const auto& id : ids) {
    spdlog::warn("job {}: FAILED: {}", id, why);
    store_.finish_job(id, v1::FAILED, why, nullptr, {}, now_us());
    publish(id, true);
  }
}

void SlurmExecutor::submit(Pending p) {
  if (p.ids.empty()) return;
  // each job's directory, scene.json and the limits from its compiled scene.
  std::vector<std::string> dirs;
  int threads = 1;
  double steps = 0;
  for (const auto& id : p.ids) {
    auto job = store_.get_job(id, {.scene = true, .result = false, .latest = false});
    if (!job || job->state() != v1::QUEUED) continue;
    if (store_.cancel_requested(id)) {
      // cancelled while its submission was on the way: it never reaches Slurm.
      if (store_.cancel_if_queued(id, now_us())) publish(id, true);
      continue;
    }
    std::string dir = opts_.workdir + "/jobs/" + id;
    try {
      fs::create_directories(dir);
      // a previous attempt's files must not be read as this one's.
      for (const char* f :
           {"samples.csv", "result.json", "particles.csv", "exit_status", "sim.err"}) {
        fs::remove(dir + "/" + f);
      }
      write_file(dir + "/scene.json", io::to_json(job->scene(), true) + "\n");
    } catch (const std::exception& e) {
      fail_unsubmitted({id}, std::string("cannot prepare the job directory: ") + e.what());
      continue;
    }
    threads = std::max(threads, std::max(1, job->scene().numerics().threads()));
    double ps = p.ids.size() == 1 ? p.particle_steps : -1;
    if (ps < 0) {
      try {
        ps = estimate_model(compile(job->scene())).particle_steps;
      } catch (const std::exception&) {
        ps = 0;  // magfilt-sim reports the error; the minimum time limit applies
      }
    }
    steps = std::max(steps, ps);
    dirs.push_back(dir);
  }
  std::vector<std::string> ids;
  for (const auto& d : dirs) ids.push_back(fs::path(d).filename().string());
  if (ids.empty()) return;
  bool array = !p.study_id.empty();
  std::string script_dir = array ? opts_.workdir + "/studies/" + p.study_id : dirs[0];
  std::string script = script_dir + "/job.sh";
  // the wrapper records magfilt-sim's exit status next to its output: the daemon reads
  // it even when Slurm has long forgotten the job.
  std::string text = "#!/bin/bash\n# written by magfiltd (Slurm executor)\n";
  if (array) {
    text += "dirs=(";
    for (const auto& d : dirs) text += "\n  " + q(d);
    text += "\n)\ndir=${dirs[$SLURM_ARRAY_TASK_ID]}\n";
  } else {
    text += "dir=" + q(dirs[0]) + "\n";
  }
  text += q(opts_.sim_path) + " \"$dir/scene.json\" --out \"$dir\" 2>\"$dir/sim.err\"\n" +
          "rc=$?\necho $rc >\"$dir/exit_status.tmp\" && mv \"$dir/exit_status.tmp\" " +
          "\"$dir/exit_status\"\nexit $rc\n";
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.push_back("--job-name=magfilt-" + (array ? p.study_id : ids[0]));
  argv.push_back("--chdir=" + script_dir);
  argv.push_back("--output=" + script_dir + (array ? "/slurm-%a.out" : "/slurm.out"));
  argv.push_back("--cpus-per-task=" + std::to_string(threads));
  argv.push_back("--ntasks=1");
  // a node failure ends the job FAILED (NODE_FAIL) instead of re-running it behind the
  // daemon's back over samples it already imported.
  argv.push_back("--no-requeue");
  argv.push_back("--time=" + std::to_string(time_limit_minutes(steps, threads)));
  if (!opts_.partition.empty()) argv.push_back("--partition=" + opts_.partition);
  if (!opts_.account.empty()) argv.push_back("--account=" + opts_.account);
  for (const auto& a : opts_.sbatch_args) argv.push_back(a);
  if (array) {
    std::string spec = "--array=0-" + std::to_string(ids.size() - 1);
    if (opts_.array_throttle > 0) spec += "%" + std::to_string(opts_.array_throttle);
    argv.push_back(spec);
  }
  argv.push_back(script);
  try {
    fs::create_directories(script_dir);
    write_file(script, text);
    fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  } catch (const std::exception& e) {
    fail_unsubmitted(ids, std::string("cannot write the batch script: ") + e.what());
    return;
  }
  auto r = run_command(argv, 60);
  std::string out = r.out.substr(0, r.out.find_first_of(";\n"));
  bool numeric = !out.empty() && out.find_first_not_of("0123456789") == std::string::npos;
  if (!r.ok() || !numeric) {
    fail_unsubmitted(ids, "sbatch refused the job: " +
                              (r.ok() ? "no job id in its answer '" + r.out + "'" : r.reason()));
    return;
  }
  if (array) store_.set_study_array(p.study_id, out);
  spdlog::info("{} {}: sbatch{} -> Slurm job {} ({} min, {} cpus per task)",
               array ? "study" : "job", array ? p.study_id : ids[0],
               array ? " --array (" + std::to_string(ids.size()) + " tasks)" : "", out,
               time_limit_minutes(steps, threads), threads);
  for (size_t i = 0; i < ids.size(); ++i) {
    TrackedJob t;
    t.id = ids[i];
    t.slurm_id = array ? out + "_" + std::to_string(i) : out;
    t.dir = dirs[i];
    t.ch = hub_.open(t.id);
    if (!store_.set_slurm_id(t.id, t.slurm_id)) {
      // cancelled or deleted while sbatch ran: the Slurm job must not run on.
      run_command({"scancel", t.slurm_id}, 30);
      continue;
    }
    std::lock_guard lk(mu_);
    active_.insert(t.id);
    tracked_.emplace(t.id, std::move(t));
  }
}

void SlurmExecutor::poll_once() {
  std::vector<Pending> todo;
  std::set<std::string> cancels;
  {
    std::lock_guard lk(mu_);
    todo.swap(pending_);
    cancels.swap(cancels_);
    // being submitted: a cancel now is remembered in the store and sent as scancel in
    // the next round (or stops the submission, see submit()).
    for (const auto& p : todo) active_.insert(p.ids.begin(), p.ids.end());
  }
  for (auto& p : todo) submit(std::move(p));
  if (!todo.empty()) {
    std::lock_guard lk(mu_);
    active_.clear();
    for (const auto& [id, t] : tracked_) active_.insert(id);
  }
  for (const auto& id : cancels) {
    auto it = tracked_.find(id);
    if (it == tracked_.end()) continue;
    it->second.cancel_requested = true;
    auto r = run_command({"scancel", it->second.slurm_id}, 30);
    spdlog::info("job {}: scancel {}{}", id, it->second.slurm_id,
                 r.ok() ? "" : " failed (" + r.reason() + "); retrying");
    if (r.ok()) {
      it->second.scancel_sent = true;
    } else {
      std::lock_guard lk(mu_);
      cancels_.insert(id);
    }
  }
  if (tracked_.empty()) return;
  update_states();
  std::vector<std::string> done;
  for (auto& [id, t] : tracked_) {
    auto fresh = read_new_samples(t);
    if (!fresh.empty()) {
      // samples mean it runs, whatever squeue said a moment ago.
      if (t.state == v1::QUEUED && store_.mark_started(id, now_us(), t.node)) {
        t.state = v1::RUNNING;
        publish(id, false);
      }
      store_.append_samples(id, fresh);
      for (const auto& s : fresh) t.ch->publish_sample(s);
      t.ch->mark_committed(fresh.back().seq());
    }
    if (t.ended) {
      finish(t);
      done.push_back(id);
    }
  }
  std::lock_guard lk(mu_);
  for (const auto& id : done) {
    tracked_.erase(id);
    active_.erase(id);
  }
}

}  // namespace magfilt
