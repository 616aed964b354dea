// limits_test.cc: per-job limits and queue bounds, checked at submission and named in
// the error; the message-size limit.
#include <gtest/gtest.h>

#include <cmath>

#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

struct Limited {
  explicit Limited(const std::string& db, ServiceLimits limits, int max_message_bytes = 64 << 20) {
    DaemonOptions o;
    o.listen = {"127.0.0.1:0"};
    o.db_path = db;
    o.workers = 1;
    o.limits = limits;
    o.max_message_bytes = max_message_bytes;
    daemon = std::make_unique<Daemon>(o);
    stub = v1::JobService::NewStub(grpc::CreateChannel(
        "127.0.0.1:" + std::to_string(daemon->port()), grpc::InsecureChannelCredentials()));
  }
  grpc::Status create(const v1::Scene& scene, v1::Job* job = nullptr) {
    v1::CreateJobRequest req;
    *req.mutable_scene() = scene;
    v1::Job j;
    return stub->CreateJob(TestDaemon::ctx().get(), req, job ? job : &j);
  }
  std::unique_ptr<Daemon> daemon;
  std::unique_ptr<v1::JobService::Stub> stub;
};

void expect_refused(const grpc::Status& st, grpc::StatusCode code,
                    const std::vector<std::string>& words) {
  EXPECT_EQ(st.error_code(), code) << st.error_message();
  for (const auto& w : words) {
    EXPECT_NE(st.error_message().find(w), std::string::npos)
        << "'" << w << "' not in: " << st.error_message();
  }
}

TEST(Limits, PerJobLimitsAreNamed) {
  TempDir dir;
  ServiceLimits lim;
  lim.max_particles = 100;
  lim.max_threads = 2;
  // a work limit between the 0.02 s and the 1 s run of the same scene.
  const double small = estimate_model(compile(tiny_scene(30))).particle_steps;
  const double large = estimate_model(compile(tiny_scene(30, 1.0))).particle_steps;
  ASSERT_GT(large, 10 * small);
  lim.max_particle_steps = std::sqrt(small * large);
  lim.max_job_memory_bytes = 1e9;
  Limited d(dir.path() + "/l.db", lim);
  EXPECT_TRUE(d.create(tiny_scene(30)).ok());
  expect_refused(d.create(tiny_scene(101)), grpc::StatusCode::INVALID_ARGUMENT,
                 {"particles.count: 101 particles exceeds", "100 per job", "--max-particles"});
  v1::Scene threads = tiny_scene(30);
  threads.mutable_numerics()->set_threads(64);
  expect_refused(d.create(threads), grpc::StatusCode::INVALID_ARGUMENT,
                 {"numerics.threads: at most 2", "got 64"});
  // 30 particles for 1 s of flow, 50 times the work of the 0.02 s accepted above.
  expect_refused(d.create(tiny_scene(30, 1.0)), grpc::StatusCode::INVALID_ARGUMENT,
                 {"stop.end_time_s: estimated work", "particle-steps", "--max-particle-steps"});
}

TEST(Limits, MemoryEstimateIsChecked) {
  TempDir dir;
  ServiceLimits lim;
  lim.max_job_memory_bytes = 64 * 1024;  // less than 1000 particles need
  Limited d(dir.path() + "/m.db", lim);
  v1::Scene s = tiny_scene(1000);
  s.mutable_domain()->set_lx_m(4e-4);
  s.mutable_domain()->set_ly_m(4e-4);
  expect_refused(d.create(s), grpc::StatusCode::INVALID_ARGUMENT,
                 {"estimated memory", "--max-job-memory-mib"});
  EXPECT_TRUE(d.create(tiny_scene(10)).ok());
}

TEST(Limits, QueueBoundsPerUserAndTotal) {
  TempDir dir;
  ServiceLimits lim;
  lim.max_queued_per_user = 2;
  Limited d(dir.path() + "/q.db", lim);
  // one job runs (one worker), the next ones queue.
  v1::Job running;
  ASSERT_TRUE(d.create(long_scene(), &running).ok());
  for (int i = 0; i < 100; ++i) {
    v1::GetJobRequest g;
    g.set_id(running.id());
    v1::Job j;
    ASSERT_TRUE(d.stub->GetJob(TestDaemon::ctx().get(), g, &j).ok());
    if (j.state() == v1::RUNNING) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(d.create(long_scene()).ok());
  EXPECT_TRUE(d.create(long_scene()).ok());
  expect_refused(d.create(long_scene()), grpc::StatusCode::RESOURCE_EXHAUSTED,
                 {"2 jobs of anonymous queued, at most 2", "--max-queued-per-user"});
  d.daemon.reset();

  ServiceLimits total;
  total.max_queued = 1;
  Limited t(dir.path() + "/q.db", total);
  // the database holds 3 QUEUED jobs from before (the running one was re-queued).
  expect_refused(t.create(tiny_scene()), grpc::StatusCode::RESOURCE_EXHAUSTED,
                 {"the queue is full", "at most 1", "--max-queued"});
}

TEST(Limits, MessageSize) {
  TempDir dir;
  Limited d(dir.path() + "/s.db", ServiceLimits{}, 1 << 20);
  v1::CreateJobRequest req;
  *req.mutable_scene() = tiny_scene();
  req.set_display_name(std::string(2 << 20, 'x'));
  v1::Job job;
  auto st = d.stub->CreateJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << st.error_message();
}

}  // namespace
}  // namespace magfilt
