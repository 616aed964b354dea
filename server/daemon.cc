// daemon.cc: start-up and graceful shutdown of magfiltd.
#include "server/daemon.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <spdlog/spdlog.h>

#include "version/version.h"

namespace magfilt {

std::string default_db_path() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/magfilt/magfilt.db";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.local/share/magfilt/magfilt.db";
}

Daemon::Daemon(DaemonOptions opts) {
  if (opts.db_path.empty()) opts.db_path = default_db_path();
  int workers = opts.workers > 0 ? opts.workers : int(std::thread::hardware_concurrency());
  // every address and its credentials are checked before anything else starts.
  std::vector<ListenAddress> addrs;
  std::vector<std::shared_ptr<grpc::ServerCredentials>> creds;
  if (opts.listen.empty()) throw ListenError("no --listen address");
  for (const auto& spec : opts.listen) {
    addrs.push_back(parse_listen(spec));
    bool plaintext = false;
    creds.push_back(server_credentials(addrs.back(), opts.tls, opts.insecure, &plaintext));
    if (plaintext) {
      spdlog::warn(
          "--insecure: serving {} in plaintext to the network; anyone on the path "
          "can read and change calls{}",
          spec, opts.auth_tokens_file.empty() ? ", and there are no tokens" : "");
    }
  }
  Authenticator auth;
  if (!opts.auth_tokens_file.empty()) {
    auto table = TokenTable::load(opts.auth_tokens_file);
    spdlog::info("bearer tokens required ({} users from {})", table.size(), opts.auth_tokens_file);
    auth = Authenticator(std::move(table));
  } else {
    spdlog::info("no --auth-tokens: every caller may see, cancel and delete every job");
  }
  // only the lock holder may re-queue the jobs a dead daemon left RUNNING
  if (opts.db_path != ":memory:") lock_ = std::make_unique<DbLock>(opts.db_path);
  store_ =
      std::make_unique<JobStore>(opts.db_path, std::max(1, opts.store_threads), opts.max_attempts);
  if (opts.db_max_bytes > 0) store_->set_max_bytes(opts.db_max_bytes);
  const auto& crashed = store_->crashed_on_open();
  for (const auto& id : store_->recovered_on_open()) {
    if (std::find(crashed.begin(), crashed.end(), id) != crashed.end()) {
      spdlog::error(
          "job {}: was RUNNING when the last daemon stopped, the {}th time in a row "
          "without a new checkpoint; FAILED (crashed the daemon {} times)",
          id, opts.max_attempts, opts.max_attempts);
    } else {
      spdlog::warn("job {}: was RUNNING when the last daemon stopped; re-queued", id);
    }
  }
  if (opts.executor == "slurm") {
    runner_ = std::make_unique<SlurmExecutor>(*store_, hub_, opts.slurm);
  } else if (opts.executor == "local") {
    runner_ = std::make_unique<JobRunner>(*store_, hub_, workers, opts.run, opts.checkpoint_every_s,
                                          opts.cores);
  } else {
    throw std::runtime_error("--executor: local or slurm (got " + opts.executor + ")");
  }
  // jobs still waiting (not handed to Slurm yet) run on this daemon's executor.
  if (int n = store_->adopt_queued(runner_->name()); n > 0) {
    spdlog::info("{} queued jobs of another executor now run on {}", n, runner_->name());
  }
  if (opts.executor == "local") {
    for (const auto& id : store_->queued_ids("local")) runner_->enqueue(id);
    if (auto n = store_->active_jobs("slurm").size(); n > 0) {
      spdlog::warn("{} jobs run on Slurm; start magfiltd --executor slurm to follow them", n);
    }
  }
  // bounded queues: a flood of calls gets RESOURCE_EXHAUSTED instead of growing memory.
  submit_exec_ = std::make_unique<Executor>("submit", std::max(1, opts.submit_threads), 256);
  store_exec_ = std::make_unique<Executor>("store", std::max(1, opts.store_threads), 4096);
  ServiceConfig cfg;
  cfg.auth = std::move(auth);
  cfg.limits = opts.limits;
  cfg.submit = submit_exec_.get();
  cfg.store = store_exec_.get();
  cfg.workers = workers;
  cfg.cores = opts.cores;
  service_ = std::make_unique<JobServiceImpl>(*store_, hub_, *runner_, std::move(cfg));

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  // no SO_REUSEPORT: a second daemon on a busy port must fail, not share the port.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  // long watch streams: clients ping every 30 s (magfilt's channel); allow that without
  // data frames, and ping idle clients every 60 s ourselves to notice dead ones.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 20000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 60000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  std::vector<int> ports(addrs.size(), 0);
  for (size_t i = 0; i < addrs.size(); ++i) {
    if (addrs[i].unix_socket) {
      // a stale socket of a dead daemon would make bind fail; anything else is not ours.
      std::error_code ec;
      if (std::filesystem::is_socket(addrs[i].path, ec)) std::filesystem::remove(addrs[i].path, ec);
      socket_paths_.push_back(addrs[i].path);
    }
    builder.AddListeningPort(addrs[i].unix_socket ? "unix:" + addrs[i].path : addrs[i].spec,
                             creds[i], &ports[i]);
  }
  builder.SetMaxReceiveMessageSize(opts.max_message_bytes);
  builder.SetMaxSendMessageSize(opts.max_message_bytes);
  builder.RegisterService(service_.get());
  // the socket is created by bind(): no other user may connect before the chmod below.
  mode_t old_umask = ::umask(0177);
  server_ = builder.BuildAndStart();
  ::umask(old_umask);
  bool bound = server_ != nullptr;
  for (size_t i = 0; i < addrs.size() && bound; ++i) bound = ports[i] != 0;
  if (!bound) {
    runner_.reset();
    submit_exec_->shutdown();
    store_exec_->shutdown();
    std::string all;
    for (const auto& a : opts.listen) all += (all.empty() ? "" : ", ") + a;
    throw std::runtime_error("cannot listen on " + all);
  }
  for (const auto& path : socket_paths_) {
    if (::chmod(path.c_str(), opts.socket_mode) != 0) {
      throw std::runtime_error("cannot chmod socket " + path);
    }
  }
  for (size_t i = 0; i < addrs.size(); ++i) {
    if (!addrs[i].unix_socket && port_ == 0) port_ = ports[i];
    spdlog::info("serving {}{}", addrs[i].unix_socket ? "unix:" + addrs[i].path : addrs[i].spec,
                 addrs[i].unix_socket ? fmt::format(" (mode {:o})", opts.socket_mode)
                 : opts.tls.enabled()
                     ? (opts.tls.client_ca_file.empty() ? " (TLS)" : " (mutual TLS)")
                 : addrs[i].loopback ? " (loopback)"
                                     : " (PLAINTEXT)");
  }
  // health: the server as a whole ("") and the job service by name
  if (auto* health = server_->GetHealthCheckService())
    health->SetServingStatus(v1::JobService::service_full_name(), true);
  runner_->start();
  spdlog::info("magfiltd {} listening on port {} (db {}, {})", build_version(), port_, opts.db_path,
               opts.executor == "slurm"
                   ? std::string("executor slurm")
                   : "executor local, " + std::to_string(workers) + " workers, checkpoints every " +
                         fmt::format("{}", opts.checkpoint_every_s) + " s");
}

Daemon::~Daemon() { shutdown(); }

void Daemon::shutdown() {
  if (stopped_) return;
  stopped_ = true;
  auto t0 = std::chrono::steady_clock::now();
  spdlog::info("shutting down");
  // every registered name ("" and magfilt.v1.JobService) answers NOT_SERVING from here on
  if (auto* health = server_->GetHealthCheckService()) health->SetServingStatus(false);
  // new calls get UNAVAILABLE; open WatchJob streams end with UNAVAILABLE and a
  // "reconnect" message, and clients resume with from_seq after the restart.
  service_->stop_accepting();
  hub_.close_all();
  // running jobs checkpoint and go back to QUEUED (JobRunner::shutdown).
  runner_->shutdown();
  // calls already taken finish (a submission in flight stays QUEUED for the next start).
  submit_exec_->shutdown();
  store_exec_->shutdown();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(2));
  server_->Wait();
  for (const auto& path : socket_paths_) ::unlink(path.c_str());
  spdlog::info("stopped in {:.2f} s",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace magfilt
