// job_store.h: the SQLite store of jobs, progress samples, results and final particles.
// WAL mode, busy_timeout, synchronous=NORMAL, writes in BEGIN IMMEDIATE transactions,
// prepared statements only, migrations via PRAGMA user_version. Thread-safe: writes go
// through one connection behind a mutex (batched, so contention is low); reads use a pool
// of read-only WAL connections, each in its own read transaction, so a long write (a
// large result) never stalls queries.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "magfilt/v1/job.pb.h"
#include "server/sqlite_db.h"

namespace magfilt {

struct JobFilter;  // server/list_filter.h

class JobStore {
 public:
  static constexpr int kSchemaVersion = 7;

  // opens or creates the database, migrates it to kSchemaVersion and re-queues the jobs a
  // dead daemon left RUNNING (CANCELLED instead when a cancel had been requested; FAILED
  // when the job has now crashed max_attempts runs in a row without a new checkpoint).
  explicit JobStore(const std::string& path, int readers = kDefaultReaders,
                    int max_attempts = kDefaultMaxAttempts);
  static constexpr int kDefaultReaders = 4;
  static constexpr int kDefaultMaxAttempts = 3;

  int schema_version();
  // caps the database file (PRAGMA max_page_count): a write beyond fails with
  // SQLITE_FULL, as on a full disk.
  void set_max_bytes(int64_t bytes);
  // ids re-queued (or cancelled) when this store was opened.
  const std::vector<std::string>& recovered_on_open() const { return recovered_; }
  // of those, the ids that FAILED for crashing the daemon max_attempts times.
  const std::vector<std::string>& crashed_on_open() const { return crashed_; }

  // inserts a new QUEUED job; returns after the commit. job: id, display_name,
  // scene_hash, create_time, code_version; scene_json is the canonical scene.
  void insert_job(const v1::Job& job, const std::string& scene_json);
  // the same, unless QUEUED jobs already number max_total (all users) or max_per_user
  // (of job.owner()); counted and inserted in one transaction. Returns "" when inserted,
  // else which bound refused it. A bound <= 0 is no bound.
  std::string insert_job_bounded(const v1::Job& job, const std::string& scene_json,
                                 int64_t max_total, int64_t max_per_user);

  struct GetOptions {
    bool scene = true;
    bool result = true;
    bool latest = true;
  };
  std::optional<v1::Job> get_job(const std::string& id, GetOptions opts);
  std::optional<v1::Job> get_job(const std::string& id) { return get_job(id, GetOptions{}); }

  // newest first, scenes omitted. before_key 0 = from the newest; next_key 0 = last page.
  struct Page {
    std::vector<v1::Job> jobs;
    int64_t next_key = 0;
  };
  // study_id: only that study's jobs ("" for all).
  Page list_jobs(int page_size, int64_t before_key, v1::JobState filter,
                 const std::string& study_id = "");

  // --- filters, idempotent creates, page-token key (job_store_requests.cc) ---
  // newest first as list_jobs, with the conditions of a parsed ListJobs filter
  // (server/list_filter.h; its parameters numbered from kFilterFirstParam).
  static constexpr int kFilterFirstParam = 3;
  Page list_jobs_filtered(int page_size, int64_t before_key, const JobFilter& filter);
  enum class CreateOutcome { kInserted, kExisting, kConflict, kFull };
  // as insert_job_bounded, for a request with a request_id: a job of the same owner with
  // that request_id already stored is kExisting (same request_hash; *existing_id set) or
  // kConflict (another request); checked and inserted in one transaction. *why: the
  // bound that refused a kFull.
  CreateOutcome insert_job_once(const v1::Job& job, const std::string& scene_json,
                                int64_t max_total, int64_t max_per_user,
                                const std::string& request_id, const std::string& request_hash,
                                std::string* existing_id, std::string* why);
  // the job id created by (owner, request_id) with its request_hash, if stored.
  std::optional<std::pair<std::string, std::string>> find_request(const std::string& owner,
                                                                  const std::string& request_id);
  // the database's key for page tokens (server/page_token.h).
  std::string page_token_key();

  // QUEUED job ids, oldest first (the run queue after a restart); executor: only that
  // executor's ("" for all).
  std::vector<std::string> queued_ids(const std::string& executor = "");

  // --- executors (job_store_executors.cc) ---
  // QUEUED jobs not yet handed to Slurm (no slurm_job_id) move to `executor`, so that a
  // daemon restarted with another --executor runs what is still waiting. Returns how many.
  int adopt_queued(const std::string& executor);
  // QUEUED and RUNNING jobs of an executor, oldest first, without scene and result.
  std::vector<v1::Job> active_jobs(const std::string& executor);
  // the Slurm id of a QUEUED job (false when it is no longer QUEUED).
  bool set_slurm_id(const std::string& id, const std::string& slurm_job_id);
  // QUEUED -> RUNNING on `node`, keeping the samples already imported (a job that runs
  // elsewhere writes them before the daemon sees it start).
  bool mark_started(const std::string& id, int64_t start_us, const std::string& node);
  // the node of a QUEUED or RUNNING job.
  void set_node(const std::string& id, const std::string& node);
  // QUEUED or RUNNING: remember that the user cancelled the job (a restart then does not
  // run it again, and its end in Slurm reads as CANCELLED, not FAILED).
  bool request_cancel_active(const std::string& id);
  bool cancel_requested(const std::string& id);

  // --- the result cache (job_store_cache.cc) ---
  // the oldest SUCCEEDED job computed (not copied, not imported) from this canonical
  // scene hash by this code version; "" when there is none.
  std::string find_cached(const std::string& scene_hash, const std::string& code_version);
  // inserts job as a SUCCEEDED copy of the job find_cached names (result, samples and
  // particles copied, cached_from set) in one transaction; "" when no such job is stored
  // (any more), and nothing was inserted. Returns the id copied from. With a request_id
  // the copy records it, checked in the same transaction as insert_job_once does: a job
  // already stored for (owner, request_id) is put in *existing (its id and request_hash)
  // and nothing is inserted.
  std::string insert_cached(const v1::Job& job, const std::string& scene_json,
                            const std::string& request_id = "",
                            const std::string& request_hash = "",
                            std::optional<std::pair<std::string, std::string>>* existing = nullptr);
  // the results of the newest SUCCEEDED jobs computed by this daemon's executors (not
  // copies, not imports), newest first, at most limit (the measured rates a cost
  // estimate is calibrated on).
  std::vector<v1::Result> recent_results(int limit);
  // the scene of a job without the rest of the row (progress of listed jobs).
  std::optional<v1::Scene> scene_of(const std::string& id);

  // --- studies and imports (job_store_studies.cc) ---
  // the study and its QUEUED jobs (each with study_id, labels, executor set) in one
  // transaction, unless the queue bounds refuse them (as insert_job_bounded; "" when
  // inserted, else which bound). A job with cached_from set is inserted as a copy of
  // that job instead (insert_cached), or QUEUED when it is gone; *queued gets the ids
  // inserted QUEUED, in order (for the executor).
  std::string insert_study(const v1::Study& study,
                           const std::vector<std::pair<v1::Job, std::string>>& jobs,
                           int64_t max_total, int64_t max_per_user,
                           std::vector<std::string>* queued = nullptr);
  // with job_ids in combination order.
  std::optional<v1::Study> get_study(const std::string& id);
  void set_study_array(const std::string& study_id, const std::string& slurm_array_id);
  // a finished run made elsewhere, with its samples, result and particles, in one
  // transaction. job: as for insert_job plus executor, node, state, error, start and end.
  void insert_finished(const v1::Job& job, const std::string& scene_json,
                       const std::vector<v1::Sample>& samples, const v1::Result* result,
                       const std::vector<v1::Particle>& particles);

  // state transitions; each is conditional on the current state and returns false when
  // the job was not in it (so concurrent cancel/start/delete cannot both win).
  // QUEUED -> RUNNING; drops the samples of an earlier, interrupted attempt beyond its
  // checkpoint (all of them without one).
  bool mark_running(const std::string& id, int64_t start_us);
  // QUEUED -> CANCELLED.
  bool cancel_if_queued(const std::string& id, int64_t end_us);
  // RUNNING: remember the cancel so that a restart does not re-run the job.
  bool request_cancel(const std::string& id);
  // RUNNING -> QUEUED (graceful shutdown); samples beyond the checkpoint dropped, the job
  // runs again from the checkpoint. Not counted as a crash.
  bool requeue(const std::string& id);
  // RUNNING -> final state with result and particles, in one transaction.
  void finish_job(const std::string& id, v1::JobState state, const std::string& error,
                  const v1::Result* result, const std::vector<v1::Particle>& particles,
                  int64_t end_us);

  // one transaction for the whole batch.
  void append_samples(const std::string& id, const std::vector<v1::Sample>& samples);

  // a checkpoint of a running job (core/checkpoint.h bytes): taken after sample seq, at
  // step and simulated time t_s [s].
  struct Checkpoint {
    std::string bytes;
    int64_t step = 0;
    double t_s = 0;
    int64_t seq = 0;
  };
  // appends the samples (seq <= c.seq) and replaces the job's checkpoint in one
  // transaction: the stored samples always reach at least the checkpoint's seq.
  void save_checkpoint(const std::string& id, const std::vector<v1::Sample>& samples,
                       const Checkpoint& c);
  std::optional<Checkpoint> checkpoint(const std::string& id);
  // the run went on from its checkpoint: counted (resumes, where, steps saved).
  void mark_resumed(const std::string& id, int64_t step, double t_s);
  // the checkpoint could not be used: dropped with every sample (the run restarts at 0).
  void drop_checkpoint(const std::string& id);
  // samples with seq >= from_seq in seq order, at most limit.
  std::vector<v1::Sample> samples(const std::string& id, int64_t from_seq, int limit);
  int64_t max_seq(const std::string& id);
  std::vector<v1::Particle> particles(const std::string& id);

  enum class ParticlesOutcome { kOk, kNotFound, kNotFinal };
  // particles with id >= from_id in id order, at most limit, of a job in a final state
  // (job state and rows read under one lock). kNotFinal (with *state_out) while the job
  // is QUEUED or RUNNING.
  ParticlesOutcome particles_page(const std::string& id, int64_t from_id, int limit,
                                  std::vector<v1::Particle>* out, v1::JobState* state_out);

  // --- particle snapshots (job_store_snapshots.cc) ---
  // stores (or replaces: the final state taken at the last periodic snapshot's step) one
  // snapshot of a running job, in its own transaction.
  void put_snapshot(const std::string& id, const v1::Snapshot& snapshot);
  struct SnapshotInfo {
    int64_t seq = 0;
    double t_s = 0;
    int64_t step = 0;
    bool final = false;
    int64_t particles = 0;
    int64_t bytes = 0;  // stored size of its data [bytes]
  };
  // the job's snapshots with seq >= from_seq in seq order (without their particles).
  std::vector<SnapshotInfo> snapshot_index(const std::string& id, int64_t from_seq);
  // one snapshot with its particles; nullopt when there is none with that seq. Throws
  // db::DbError for stored bytes that do not parse.
  std::optional<v1::Snapshot> snapshot(const std::string& id, int64_t seq);

  enum class DeleteOutcome { kDeleted, kNotFound, kNotFinal };
  // deletes a job in a final state with its samples, result and particles.
  DeleteOutcome delete_job(const std::string& id, v1::JobState* state_out);

 private:
  // the jobs columns job_from_row reads, in its order.
  static constexpr const char* kJobCols =
      "n, id, display_name, state, scene_json, scene_hash, create_us, start_us, end_us, "
      "error, code_version, owner, executor, slurm_job_id, node, study_id, labels, attempts, "
      "resumes, resumed_t_s, resumed_step, steps_saved, "
      "(SELECT t_s FROM checkpoints c WHERE c.job_id = jobs.id), "
      "(SELECT step FROM checkpoints c WHERE c.job_id = jobs.id), "
      "(SELECT length(state) FROM checkpoints c WHERE c.job_id = jobs.id), "
      "cached_from, expected_end_t_s, expected_basis, liquid_height0_m, "
      "initial_velocity_m_per_s";
  void migrate();
  void insert_locked(const v1::Job& job, const std::string& scene_json);
  // the copy of insert_cached under mu_ in the caller's transaction; false: no source.
  bool insert_cached_locked(const v1::Job& job, const std::string& scene_json,
                            const std::string& from);
  int64_t count_queued_locked(const std::string* owner);
  void append_samples_locked(const std::string& id, const std::vector<v1::Sample>& samples);
  void insert_particles_locked(const std::string& id, const std::vector<v1::Particle>& particles);
  void recover_interrupted();
  // drops the snapshots of job id taken after its checkpoint's step (all without one):
  // the run that goes on from the checkpoint takes them again, with the same seq.
  void drop_snapshots_beyond_checkpoint_locked(const std::string& id);
  v1::Job job_from_row(db::Stmt& st, const GetOptions& opts);
  std::optional<v1::Sample> latest_sample_locked(db::Db& db, const std::string& id);
  // the jobs of a prepared list query (one row more than page_size asks: the next key),
  // each with its latest stored sample.
  Page page_of(db::Db& db, db::Stmt& st, int page_size);

  // a reader connection in a read transaction (one snapshot) until it goes out of scope;
  // the writer under mu_ for a ":memory:" database, which has no second connection.
  class Read {
   public:
    explicit Read(JobStore& s);
    ~Read();
    Read(const Read&) = delete;
    Read& operator=(const Read&) = delete;
    db::Db* operator->() { return db_; }
    db::Db& operator*() { return *db_; }

   private:
    JobStore& s_;
    db::Db* db_ = nullptr;
    int slot_ = -1;
    std::unique_lock<std::mutex> writer_;
  };
  Read reader() { return Read(*this); }

  std::mutex mu_;
  db::Db db_;
  std::mutex readers_mu_;
  std::condition_variable readers_cv_;
  std::vector<std::unique_ptr<db::Db>> readers_;
  std::vector<bool> reader_busy_;
  std::vector<std::string> recovered_;
  std::vector<std::string> crashed_;
  int max_attempts_ = kDefaultMaxAttempts;
};

// microseconds since the Unix epoch, now.
int64_t now_us();

}  // namespace magfilt
