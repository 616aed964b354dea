// daemon.h: magfiltd assembled: store, hub, worker pool and the gRPC server (health
// service and reflection on). Used by magfiltd's main and by the in-process tests.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>
#include <vector>

#include "server/auth.h"
#include "server/db_lock.h"
#include "server/job_hub.h"
#include "server/job_runner.h"
#include "server/job_service.h"
#include "server/job_store.h"
#include "server/listen.h"
#include "server/slurm_executor.h"

namespace magfilt {

struct DaemonOptions {
  // addresses to serve on: host:port (port 0 picks a free one, see Daemon::port()),
  // [IPv6]:port or unix:PATH. A non-loopback host needs tls or insecure (listen.h).
  std::vector<std::string> listen = {"127.0.0.1:50051"};
  TlsOptions tls;
  // serve plaintext on non-loopback addresses (logged as a warning).
  bool insecure = false;
  // file mode of unix:PATH sockets (owner and group may connect).
  unsigned socket_mode = 0660;
  // "USER TOKEN [admin]" lines; empty: no tokens, every caller may do everything.
  std::string auth_tokens_file;
  std::string db_path;
  // 0 means the number of cores.
  int workers = 0;
  // the cores the local executor's jobs share (0: the machine's): a job alone gets
  // numerics.threads up to all of them (server/job_threads.h).
  int cores = 0;
  // per-job limits and queue bounds (job_service.h).
  ServiceLimits limits;
  // threads compiling submissions, and threads serving store reads (each with its own
  // read-only SQLite connection).
  int submit_threads = 2;
  int store_threads = 4;
  // largest request or response message [bytes].
  int max_message_bytes = 64 << 20;
  // cap on the database size [bytes] (SQLite max_page_count; 0: none): a write that
  // would grow it beyond fails like a full disk, and only the job writing fails.
  int64_t db_max_bytes = 0;
  // wall time between checkpoints of a running job [s] (0: only at shutdown); a job
  // interrupted by a stop or a crash goes on from its last checkpoint.
  double checkpoint_every_s = JobRunner::kDefaultCheckpointEveryS;
  // a job whose runs ended this many times in a row with the daemon dead before it wrote
  // a new checkpoint FAILS ("crashed the daemon N times") instead of running again.
  int max_attempts = JobStore::kDefaultMaxAttempts;
  // empty: the core (run_scene with the model compiled at submission); tests replace it.
  RunFn run;
  // where jobs run: "local" (the worker pool) or "slurm" (job_executor.h).
  std::string executor = "local";
  SlurmOptions slurm;
};

class Daemon {
 public:
  // takes the database lock (one daemon per database, db_lock.h), opens the store
  // (migrating it, re-queuing interrupted jobs), queues every QUEUED job, starts the
  // workers and the server. Throws std::runtime_error when another daemon holds the
  // database or it cannot listen.
  explicit Daemon(DaemonOptions opts);
  ~Daemon();

  // the port of the first TCP address (0 when there is none).
  int port() const { return port_; }
  JobStore& store() { return *store_; }

  // graceful stop: workers interrupted (running jobs back to QUEUED), watchers told to
  // reconnect, then the server stops. Idempotent.
  void shutdown();

 private:
  std::unique_ptr<DbLock> lock_;  // first: nothing touches the database before it is held
  std::unique_ptr<JobStore> store_;
  JobHub hub_;
  std::unique_ptr<Executor> submit_exec_;
  std::unique_ptr<Executor> store_exec_;
  std::unique_ptr<JobExecutor> runner_;
  std::unique_ptr<JobServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::vector<std::string> socket_paths_;
  bool stopped_ = false;
};

// $XDG_DATA_HOME/magfilt/magfilt.db, else ~/.local/share/magfilt/magfilt.db.
std::string default_db_path();

}  // namespace magfilt
