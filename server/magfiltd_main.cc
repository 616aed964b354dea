// magfiltd: the magfilt job daemon. Options come from the command line and from a TOML
// config file (--config; the command line overrides it); `magfiltd backup PATH` copies a
// live database.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "server/backup.h"
#include "server/checkpoint_interval.h"
#include "server/daemon.h"
#include "version/version.h"

namespace {

// the daemon must be gone this long after SIGTERM/SIGINT, whatever it was doing [s];
// jobs it could not checkpoint in time resume from their last checkpoint.
constexpr double kExitWithinS = 9.5;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"magfiltd: runs queued magnetic cake filtration jobs and serves them over gRPC"};
  app.set_config("--config", "", "TOML file of these options (the command line overrides it)");
  // a misspelt option in the file is an error, not silently ignored.
  app.allow_config_extras(CLI::config_extras_mode::error);
  magfilt::DaemonOptions opts;
  opts.db_path = magfilt::default_db_path();
  std::string log_level = "info";
  std::string socket_mode = "0660";
  double max_job_memory_mib = opts.limits.max_job_memory_bytes / 1048576.0;
  double max_snapshot_mib = opts.limits.max_snapshot_bytes / 1048576.0;
  double max_db_mib = 0;
  double max_message_mib = opts.max_message_bytes / 1048576.0;
  app.set_version_flag("--version", magfilt::build_version());

  app.add_option("--db", opts.db_path, "SQLite database file")->capture_default_str();
  app.add_option("--workers", opts.workers, "worker threads running jobs (0: one per core)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--cores", opts.cores,
                 "cores the jobs share (0: the machine's): a job running alone gets "
                 "numerics.threads up to all of them, and steps on one thread while other "
                 "jobs take the cores (numerics.threads_fixed: cores / workers)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();

  auto* ckpt = "Checkpoints";
  app.add_option("--checkpoint-every", opts.checkpoint_every_s,
                 fmt::format("wall time between checkpoints of a running job [s] (fractions "
                             "allowed; 0: only at shutdown); longer for a scene whose checkpoint "
                             "would take more than {:g} % of the job's time; a job interrupted "
                             "by a stop or a crash goes on from its last checkpoint",
                             100 * magfilt::CheckpointInterval::kMaxShare))
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str()
      ->group(ckpt);
  app.add_option("--max-attempts", opts.max_attempts,
                 "runs in a row that may end with the daemon dead before the job wrote a new "
                 "checkpoint; then the job FAILS (crashed the daemon N times)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str()
      ->group(ckpt);

  auto* net = "Network and access";
  app.add_option("--listen", opts.listen,
                 "address to serve on, repeatable: HOST:PORT, [IPv6]:PORT or unix:PATH. A "
                 "non-loopback HOST needs --tls-cert/--tls-key or --insecure")
      ->default_str("127.0.0.1:50051")
      ->group(net);
  app.add_option("--socket-mode", socket_mode, "file mode of unix:PATH sockets (octal)")
      ->capture_default_str()
      ->group(net);
  app.add_option("--tls-cert", opts.tls.cert_file, "PEM certificate chain of this server")
      ->group(net);
  app.add_option("--tls-key", opts.tls.key_file, "PEM private key of --tls-cert")->group(net);
  app.add_option("--tls-client-ca", opts.tls.client_ca_file,
                 "PEM CA bundle; clients must present a certificate it signed (mutual TLS)")
      ->group(net);
  app.add_flag("--insecure", opts.insecure,
               "serve plaintext on non-loopback addresses (anyone on the network path can "
               "read and change calls)")
      ->group(net);
  app.add_option("--auth-tokens", opts.auth_tokens_file,
                 "file of 'USER TOKEN [admin]' lines, not readable by others; every call "
                 "then needs one of the tokens")
      ->group(net);
  app.add_option("--max-message-mib", max_message_mib, "largest request or response [MiB]")
      ->check(CLI::Range(1.0, 1024.0))
      ->capture_default_str()
      ->group(net);

  auto* lim = "Limits";
  app.add_option("--max-queued", opts.limits.max_queued, "QUEUED jobs of all users (0: no bound)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-queued-per-user", opts.limits.max_queued_per_user,
                 "QUEUED jobs of one user (0: no bound)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-particles", opts.limits.max_particles, "particles per job (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-job-memory-mib", max_job_memory_mib,
                 "estimated memory per job [MiB] (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-threads", opts.limits.max_threads,
                 "numerics.threads per job (0: this machine's cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-particle-steps", opts.limits.max_particle_steps,
                 "estimated work per job, particles x steps (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-snapshot-mib", max_snapshot_mib,
                 "stored particle snapshots per job (output.snapshot_interval_s) [MiB] (0: no "
                 "limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--max-db-mib", max_db_mib,
                 "cap on the database size [MiB]; a job whose writes would pass it FAILS, "
                 "the daemon goes on (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(lim);
  app.add_option("--submit-threads", opts.submit_threads,
                 "threads compiling and storing submissions")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group(lim);
  app.add_option("--store-threads", opts.store_threads,
                 "threads (each with a read-only SQLite connection) answering queries")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group(lim);

  auto* ex = "Executor (where jobs run)";
  app.add_option("--executor", opts.executor,
                 "local: the worker pool; slurm: one sbatch per job, one sbatch --array per "
                 "study (docs/scaling.md)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str()
      ->group(ex);
  app.add_option("--slurm-workdir", opts.slurm.workdir,
                 "work directory on a path the Slurm nodes share (jobs/ID/ and studies/ID/ "
                 "under it); required with --executor slurm")
      ->group(ex);
  app.add_option("--slurm-sim", opts.slurm.sim_path,
                 "magfilt-sim as the nodes run it (default: the one beside magfiltd)")
      ->group(ex);
  app.add_option("--slurm-partition", opts.slurm.partition, "sbatch --partition")->group(ex);
  app.add_option("--slurm-account", opts.slurm.account, "sbatch --account")->group(ex);
  app.add_option("--slurm-sbatch-arg", opts.slurm.sbatch_args,
                 "further sbatch option, one argument each, repeatable (e.g. --qos=normal)")
      ->group(ex);
  app.add_option("--slurm-array-throttle", opts.slurm.array_throttle,
                 "at most this many tasks of a study run at once (--array=0-N%T; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(ex);
  app.add_option("--slurm-poll-s", opts.slurm.poll_s,
                 "seconds between polls of squeue and the jobs' samples files")
      ->check(CLI::Range(0.05, 600.0))
      ->capture_default_str()
      ->group(ex);
  app.add_option("--slurm-time-factor", opts.slurm.time_factor,
                 "sbatch --time = factor x the scene's estimated run time")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str()
      ->group(ex);
  app.add_option("--slurm-time-min", opts.slurm.time_min_minutes,
                 "smallest sbatch --time [minutes]")
      ->check(CLI::Range(1, 525600))
      ->capture_default_str()
      ->group(ex);
  app.add_option("--slurm-particle-step-s", opts.slurm.particle_step_s,
                 "cost of one particle-step on one thread of a node [s], for --time")
      ->check(CLI::Range(1e-12, 1.0))
      ->capture_default_str()
      ->group(ex);

  bool print_config = false;
  app.add_flag("--print-config", print_config,
               "print every option with its value and description as TOML (a config file "
               "to start from), then exit")
      ->configurable(false);

  std::string backup_path;
  auto* backup = app.add_subcommand(
      "backup", "copy the database (--db) to PATH while magfiltd may be running; exits");
  backup->add_option("path", backup_path, "new file to write (must not exist)")
      ->required()
      ->configurable(false);
  // `magfiltd backup --db FILE PATH`: the daemon's options after the subcommand too.
  backup->fallthrough();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (print_config) {
    std::cout << app.config_to_str(/*default_also=*/true, /*write_description=*/true);
    return 0;
  }
  // logs to stderr; stdout stays free.
  spdlog::set_default_logger(spdlog::stderr_color_mt("magfiltd"));
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");

  if (*backup) {
    try {
      auto r = magfilt::backup_database(opts.db_path, backup_path);
      spdlog::info("backup: {} -> {} ({} pages, integrity {})", opts.db_path, backup_path, r.pages,
                   r.integrity);
      return r.integrity == "ok" ? 0 : 1;
    } catch (const std::exception& e) {
      spdlog::critical("backup: {}", e.what());
      return 1;
    }
  }

  try {
    size_t used = 0;
    opts.socket_mode = unsigned(std::stoul(socket_mode, &used, 8));
    if (used != socket_mode.size() || opts.socket_mode > 0777) throw std::invalid_argument("");
  } catch (const std::exception&) {
    spdlog::critical("--socket-mode: an octal mode in [0, 0777] (got {})", socket_mode);
    return 2;
  }
  opts.limits.max_job_memory_bytes = max_job_memory_mib * 1048576.0;
  opts.limits.max_snapshot_bytes = max_snapshot_mib * 1048576.0;
  opts.db_max_bytes = int64_t(max_db_mib * 1048576.0);
  opts.max_message_bytes = int(max_message_mib * 1048576.0);

  // SIGINT/SIGTERM are taken synchronously by sigwait below; block them before any thread
  // starts so that every thread inherits the mask.
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  try {
    auto dir = std::filesystem::path(opts.db_path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    magfilt::Daemon daemon(opts);
    int sig = 0;
    sigwait(&sigs, &sig);
    spdlog::info("received {}; stopping (at most {} s)", sig == SIGINT ? "SIGINT" : "SIGTERM",
                 kExitWithinS);
    // a bounded stop: a second signal, or the time running out, ends the process at once
    // (the store is consistent at every commit; interrupted jobs re-run from their last
    // checkpoint on the next start).
    std::thread([sigs] {
      timespec limit{long(kExitWithinS), long((kExitWithinS - long(kExitWithinS)) * 1e9)};
      int got = sigtimedwait(&sigs, nullptr, &limit);
      spdlog::error("{}; exiting now", got > 0 ? "second signal" : "shutdown took too long");
      spdlog::default_logger()->flush();
      _exit(1);
    }).detach();
    daemon.shutdown();
  } catch (const magfilt::ListenError& e) {
    spdlog::critical("magfiltd: {}", e.what());
    return 2;
  } catch (const magfilt::TokenFileError& e) {
    spdlog::critical("magfiltd: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("magfiltd: {}", e.what());
    return 1;
  }
  return 0;
}
