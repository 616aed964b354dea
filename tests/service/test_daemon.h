// test_daemon.h: an in-process magfiltd on a free loopback port, with a client stub.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "magfilt/v1/service.grpc.pb.h"
#include "server/daemon.h"
#include "test_util.h"

namespace magfilt {

class TestDaemon {
 public:
  // cores: the cores the jobs share (0: the machine's)
  explicit TestDaemon(const std::string& db_path, int workers = 2, RunFn run = nullptr,
                      int cores = 0) {
    // daemon logs to stderr so that tests can capture the CLI's stdout.
    static bool logger = [] {
      spdlog::set_default_logger(spdlog::stderr_color_mt("magfiltd-test"));
      return true;
    }();
    (void)logger;
    DaemonOptions o;
    o.listen = {"127.0.0.1:0"};  // the kernel picks a free port
    o.db_path = db_path;
    o.workers = workers;
    o.run = std::move(run);
    o.cores = cores;
    daemon_ = std::make_unique<Daemon>(o);
    addr_ = "127.0.0.1:" + std::to_string(daemon_->port());
    stub_ = v1::JobService::NewStub(grpc::CreateChannel(addr_, grpc::InsecureChannelCredentials()));
  }
  Daemon& daemon() { return *daemon_; }
  v1::JobService::Stub& stub() { return *stub_; }
  const std::string& addr() const { return addr_; }
  void shutdown() { daemon_->shutdown(); }

  // a client context with a deadline, as every unary call should have.
  static std::unique_ptr<grpc::ClientContext> ctx(double seconds = 10) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::milliseconds(int64_t(seconds * 1000)));
    return c;
  }

 private:
  std::unique_ptr<Daemon> daemon_;
  std::string addr_;
  std::unique_ptr<v1::JobService::Stub> stub_;
};

// upper bound of any wait on the daemon [s]: generous, so that a loaded machine slows a
// test down but does not fail it (ctest's per-test timeout is 120 s).
constexpr double kWaitBoundS = 90;

// waits for the job to reach `state`, on its WatchJob events (the stream sends the job
// first and again on every state change); returns the job as last seen, in `state` unless
// the job ended in another final state or the bound passed.
inline v1::Job wait_for_state(TestDaemon& d, const std::string& id, v1::JobState state) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(int64_t(kWaitBoundS * 1000)));
  v1::WatchJobRequest req;
  req.set_id(id);
  req.set_from_seq(int64_t(1) << 60);  // past any sample: job events only
  auto reader = d.stub().WatchJob(&ctx, req);
  v1::Job last;
  v1::WatchJobEvent ev;
  while (reader->Read(&ev)) {
    if (!ev.has_job()) continue;
    last = ev.job();
    if (last.state() == state) {
      ctx.TryCancel();
      break;
    }
  }
  (void)reader->Finish();
  return last;
}

}  // namespace magfilt
