// load_client.cc: magfilt-load, a load test of a running magfiltd (loopback only).
// N concurrent clients, each on its own channel, loop: submit a small job, cancel every
// fifth, watch it to its end, list and get; one more client may submit jobs with a large
// final result (--big-particles) so that the daemon writes many particle rows meanwhile.
// Bounded in time (--seconds) and count (--jobs-per-client). At the end every accepted
// job must reach a final state with all its samples stored (1..latest.seq, no gaps).
// Prints API throughput, p50/p99 latency per method, the daemon's peak RSS (VmHWM of
// --daemon-pid) and the job accounting; exits 1 when a job was lost or incomplete.
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "client/address.h"
#include "io/scene_json.h"
#include "magfilt/v1/service.grpc.pb.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace magfilt;

struct Stats {
  std::mutex mu;
  std::map<std::string, std::vector<double>> latency_ms;
  std::map<std::string, int64_t> errors;
  std::vector<std::string> accepted;
  int64_t rejected_busy = 0;
  int64_t watch_samples = 0;
  int64_t watch_gaps = 0;
  void add(const std::string& what, double ms, const grpc::Status& st) {
    std::lock_guard lk(mu);
    latency_ms[what].push_back(ms);
    if (!st.ok()) errors[what + " " + std::to_string(int(st.error_code()))]++;
  }
};

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::unique_ptr<grpc::ClientContext> ctx(double s = 30) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(int64_t(s * 1e3)));
  return c;
}

// the service tests' tiny filtration scene: 30 particles, end_time_s of flow.
v1::Scene small_scene(double end_time_s, int seed) {
  auto s = io::scene_from_json(R"({
    "name": "load",
    "domain": {"lx_m": 1e-4, "ly_m": 1e-4, "liquid_height_m": 3e-4},
    "particles": {"density_kg_m3": 2500, "diameter_m": 1e-5, "count": 30, "seed": 1},
    "contact": {"stiffness_model": "FORCE_EQUILIBRIUM", "restitution": 0.5},
    "process": {"mode": "CONSTANT_PRESSURE", "pressure_pa": 1e4, "medium_resistance_per_m": 1e12},
    "numerics": {"sample_interval_s": 5e-4},
    "stop": {"end_time_s": 0.005}
  })");
  s.mutable_stop()->set_end_time_s(end_time_s);
  s.mutable_particles()->set_seed(seed);
  return s;
}

// many particles, a few steps: the final write is the large part.
v1::Scene big_scene(int particles) {
  v1::Scene s = small_scene(1.0, 3);
  double side = std::cbrt(double(particles) * 5.24e-16 / 0.05 / 3.0);  // 5 % solids, h = 3 side
  s.mutable_domain()->set_lx_m(side);
  s.mutable_domain()->set_ly_m(side);
  s.mutable_domain()->set_liquid_height_m(3 * side);
  s.mutable_particles()->set_count(particles);
  s.mutable_stop()->set_max_steps(2);
  s.mutable_numerics()->set_sample_interval_s(1.0);
  return s;
}

int64_t peak_rss_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6));
  }
  return -1;
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t i = size_t(std::min<double>(double(v.size() - 1), std::ceil(p * double(v.size())) - 1));
  return v[i];
}

bool is_final(v1::JobState s) {
  return s == v1::SUCCEEDED || s == v1::FAILED || s == v1::CANCELLED;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"magfilt-load: concurrent clients against a running magfiltd (loopback)"};
  std::string server = "127.0.0.1:50051";
  int clients = 50, jobs_per_client = 1000, big_particles = 0, daemon_pid = 0;
  double seconds = 20, end_time_s = 0.005;
  app.add_option("--server", server)->capture_default_str();
  app.add_option("--clients", clients)->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--seconds", seconds, "submit for this long [s]")->capture_default_str();
  app.add_option("--jobs-per-client", jobs_per_client)->capture_default_str();
  app.add_option("--end-time", end_time_s, "simulated time of each small job [s]")
      ->capture_default_str();
  app.add_option("--big-particles", big_particles,
                 "one more client submits jobs of this many particles (0: none)")
      ->capture_default_str();
  app.add_option("--daemon-pid", daemon_pid, "magfiltd's pid, for its peak RSS");
  CLI11_PARSE(app, argc, argv);
  if (!is_unix_target(server) && !is_loopback_host(target_host(server))) {
    std::fprintf(stderr, "magfilt-load: loopback or unix: servers only (got %s)\n", server.c_str());
    return 2;
  }

  Stats stats;
  std::atomic<bool> stop{false};
  const auto t_start = Clock::now();
  auto channel = [&] {
    grpc::ChannelArguments a;
    // one connection per client, as separate processes would have.
    a.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    return grpc::CreateCustomChannel(server, grpc::InsecureChannelCredentials(), a);
  };

  auto client = [&](int index) {
    auto stub = v1::JobService::NewStub(channel());
    for (int n = 0; n < jobs_per_client && !stop; ++n) {
      v1::CreateJobRequest cr;
      *cr.mutable_scene() = small_scene(end_time_s, 1 + index * 1000 + n);
      cr.set_display_name("load-" + std::to_string(index));
      v1::Job job;
      auto t0 = Clock::now();
      auto st = stub->CreateJob(ctx().get(), cr, &job);
      stats.add("CreateJob", ms_since(t0), st);
      if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
        std::lock_guard lk(stats.mu);
        stats.rejected_busy++;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        continue;
      }
      if (!st.ok()) continue;
      {
        std::lock_guard lk(stats.mu);
        stats.accepted.push_back(job.id());
      }
      if (n % 5 == 4) {
        v1::CancelJobRequest c;
        c.set_id(job.id());
        v1::Job after;
        t0 = Clock::now();
        stats.add("CancelJob", ms_since(t0), stub->CancelJob(ctx().get(), c, &after));
      }
      // watch to the end; samples must come 1, 2, 3, ...
      {
        grpc::ClientContext wc;
        wc.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
        v1::WatchJobRequest wr;
        wr.set_id(job.id());
        t0 = Clock::now();
        auto reader = stub->WatchJob(&wc, wr);
        v1::WatchJobEvent ev;
        int64_t next = 1, got = 0, gaps = 0;
        bool first = true;
        while (reader->Read(&ev)) {
          if (first) {
            stats.add("WatchJob first event", ms_since(t0), grpc::Status::OK);
            first = false;
          }
          if (ev.has_sample()) {
            if (ev.sample().seq() != next) gaps++;
            next = ev.sample().seq() + 1;
            got++;
          }
        }
        auto wst = reader->Finish();
        stats.add("WatchJob stream", ms_since(t0), wst);
        std::lock_guard lk(stats.mu);
        stats.watch_samples += got;
        stats.watch_gaps += gaps;
      }
      v1::ListJobsRequest lr;
      lr.set_page_size(20);
      v1::ListJobsResponse lresp;
      t0 = Clock::now();
      stats.add("ListJobs", ms_since(t0), stub->ListJobs(ctx().get(), lr, &lresp));
      v1::GetJobRequest gr;
      gr.set_id(job.id());
      v1::Job got;
      t0 = Clock::now();
      stats.add("GetJob", ms_since(t0), stub->GetJob(ctx().get(), gr, &got));
    }
  };

  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i) threads.emplace_back(client, i);
  int big_jobs = 0;
  std::thread big;
  if (big_particles > 0) {
    big = std::thread([&] {
      auto stub = v1::JobService::NewStub(channel());
      while (!stop) {
        v1::CreateJobRequest cr;
        *cr.mutable_scene() = big_scene(big_particles);
        cr.set_display_name("load-big");
        v1::Job job;
        auto t0 = Clock::now();
        auto st = stub->CreateJob(ctx(120).get(), cr, &job);
        stats.add("CreateJob (big)", ms_since(t0), st);
        if (!st.ok()) {
          std::fprintf(stderr, "big job refused: %s\n", st.error_message().c_str());
          return;
        }
        {
          std::lock_guard lk(stats.mu);
          stats.accepted.push_back(job.id());
        }
        big_jobs++;
        // wait for it to finish before the next one.
        for (int i = 0; i < 6000 && !stop; ++i) {
          v1::GetJobRequest gr;
          gr.set_id(job.id());
          v1::Job j;
          if (stub->GetJob(ctx().get(), gr, &j).ok() && is_final(j.state())) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(int64_t(seconds * 1e3)));
  stop = true;
  for (auto& t : threads) t.join();
  if (big.joinable()) big.join();
  const double load_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  // every accepted job: final, with samples 1..latest.seq stored.
  auto stub = v1::JobService::NewStub(channel());
  int64_t final_jobs = 0, incomplete = 0, lost = 0, samples_total = 0;
  std::map<std::string, int64_t> by_state;
  for (const auto& id : stats.accepted) {
    v1::Job job;
    grpc::Status st;
    for (int i = 0; i < 1200; ++i) {
      v1::GetJobRequest gr;
      gr.set_id(id);
      st = stub->GetJob(ctx().get(), gr, &job);
      if (!st.ok() || is_final(job.state())) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!st.ok()) {
      lost++;
      continue;
    }
    if (!is_final(job.state())) {
      incomplete++;
      continue;
    }
    final_jobs++;
    by_state[v1::JobState_Name(job.state())]++;
    int64_t next = 1;
    v1::ListSamplesRequest sr;
    sr.set_id(id);
    sr.set_from_seq(1);
    while (true) {
      v1::ListSamplesResponse resp;
      if (!stub->ListSamples(ctx().get(), sr, &resp).ok()) break;
      for (const auto& s : resp.samples()) {
        if (s.seq() != next) break;
        next++;
      }
      if (resp.next_seq() == 0) break;
      sr.set_from_seq(resp.next_seq());
    }
    samples_total += next - 1;
    if (next - 1 != job.latest().seq()) incomplete++;
  }

  int64_t calls = 0;
  std::vector<double> all;
  for (auto& [k, v] : stats.latency_ms) {
    if (k == "WatchJob stream") continue;  // a stream lasts as long as its job
    calls += int64_t(v.size());
    all.insert(all.end(), v.begin(), v.end());
  }
  std::printf("magfilt-load: %d clients, %.1f s, %s%s\n", clients, load_s, server.c_str(),
              big_particles > 0 ? (", big jobs of " + std::to_string(big_particles) +
                                   " particles: " + std::to_string(big_jobs))
                                      .c_str()
                                : ", no big result");
  std::printf("API calls: %lld in %.1f s = %.1f calls/s; latency p50 %.1f ms, p99 %.1f ms\n",
              (long long)calls, load_s, double(calls) / load_s, pct(all, 0.5), pct(all, 0.99));
  for (auto& [k, v] : stats.latency_ms) {
    std::printf("  %-22s n=%-6zu p50 %8.1f ms  p99 %8.1f ms  max %8.1f ms\n", k.c_str(), v.size(),
                pct(v, 0.5), pct(v, 0.99), v.empty() ? 0 : *std::max_element(v.begin(), v.end()));
  }
  for (auto& [k, n] : stats.errors) std::printf("  errors %s: %lld\n", k.c_str(), (long long)n);
  std::printf("jobs: %zu accepted, %lld final (", stats.accepted.size(), (long long)final_jobs);
  for (auto& [k, n] : by_state) std::printf(" %s %lld", k.c_str(), (long long)n);
  std::printf(" ), %lld lost, %lld without all samples; %lld refused busy\n", (long long)lost,
              (long long)incomplete, (long long)stats.rejected_busy);
  std::printf("samples: %lld stored in order; %lld watched, %lld watch gaps\n",
              (long long)samples_total, (long long)stats.watch_samples,
              (long long)stats.watch_gaps);
  if (daemon_pid > 0) {
    std::printf("magfiltd peak RSS: %.1f MiB\n", double(peak_rss_kib(daemon_pid)) / 1024.0);
  }
  bool ok = lost == 0 && incomplete == 0 && stats.watch_gaps == 0 && !stats.accepted.empty();
  std::printf("%s\n", ok ? "ok: every accepted job reached a final state with all its samples"
                         : "FAIL: jobs lost, unfinished or incomplete");
  return ok ? 0 : 1;
}
