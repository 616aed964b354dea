// cli_watch.cc: `magfilt watch`: live progress, resuming with from_seq when the stream
// drops (e.g. while magfiltd restarts), for a bounded time.
#include <chrono>
#include <iostream>
#include <thread>

#include "client/cli.h"

namespace magfilt::cli {
namespace {

bool is_final(v1::JobState s) {
  return s == v1::SUCCEEDED || s == v1::FAILED || s == v1::CANCELLED;
}

// errors worth reconnecting after: the daemon went away or is restarting.
bool retryable(grpc::StatusCode c) {
  return c == grpc::StatusCode::UNAVAILABLE || c == grpc::StatusCode::CANCELLED ||
         c == grpc::StatusCode::ABORTED || c == grpc::StatusCode::INTERNAL ||
         c == grpc::StatusCode::UNKNOWN;
}

}  // namespace

int watch(const Context& ctx, const std::string& id, std::ostream& out) {
  using Clock = std::chrono::steady_clock;
  int64_t next_seq = 1;
  v1::JobState last_state = v1::JOB_STATE_UNSPECIFIED;
  auto stub = ctx.stub();
  Clock::time_point lost_since{};
  bool lost = false;
  while (true) {
    grpc::ClientContext call;  // no deadline: the stream lasts as long as the job
    v1::WatchJobRequest req;
    req.set_id(id);
    req.set_from_seq(next_seq);
    auto reader = stub->WatchJob(&call, req);
    v1::WatchJobEvent ev;
    v1::Job final_job;
    bool done = false;
    while (reader->Read(&ev)) {
      lost = false;
      if (ev.has_sample()) {
        // a resumed stream starts at next_seq; skip anything older defensively.
        if (ev.sample().seq() < next_seq) continue;
        next_seq = ev.sample().seq() + 1;
        out << sample_line(ev.sample()) << std::endl;
      } else if (ev.has_job()) {
        if (ev.job().state() != last_state) {
          std::cerr << state_line(ev.job()) << std::endl;
          last_state = ev.job().state();
        }
        if (is_final(ev.job().state())) {
          final_job = ev.job();
          done = true;
        }
      }
    }
    auto st = reader->Finish();
    if (done) return final_job.state() == v1::SUCCEEDED ? kExitOk : kExitJobFailed;
    if (st.ok()) {
      std::cerr << "magfilt: watch: stream ended before the job finished\n";
      return kExitError;
    }
    if (!retryable(st.error_code())) return fail("watch", st);
    // bounded reconnect: from the first failure on, for ctx.reconnect_s.
    if (!lost) {
      lost = true;
      lost_since = Clock::now();
      std::cerr << "magfilt: watch: stream lost (" << st.error_message()
                << "); reconnecting from sample " << next_seq << std::endl;
    }
    if (std::chrono::duration<double>(Clock::now() - lost_since).count() > ctx.reconnect_s) {
      return fail("watch", st);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
}

}  // namespace magfilt::cli
