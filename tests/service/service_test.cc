// service_test.cc: JobService in-process on a loopback port, with the real core.
#include <chrono>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "test_daemon.h"

namespace magfilt {
namespace {

struct Watched {
  std::vector<v1::Sample> samples;
  std::vector<v1::Job> jobs;
  grpc::Status status;
};

// reads a WatchJob stream to its end, or stops after stop_after samples.
Watched watch(v1::JobService::Stub& stub, const std::string& id, int64_t from_seq,
              size_t stop_after = SIZE_MAX) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(int64_t(kWaitBoundS * 1000)));
  v1::WatchJobRequest req;
  req.set_id(id);
  req.set_from_seq(from_seq);
  auto reader = stub.WatchJob(&ctx, req);
  Watched w;
  v1::WatchJobEvent ev;
  while (reader->Read(&ev)) {
    if (ev.has_sample()) w.samples.push_back(ev.sample());
    if (ev.has_job()) w.jobs.push_back(ev.job());
    if (w.samples.size() >= stop_after) {
      ctx.TryCancel();
      break;
    }
  }
  w.status = reader->Finish();
  return w;
}

v1::Job create(TestDaemon& d, const v1::Scene& scene, const std::string& name = "") {
  v1::CreateJobRequest req;
  *req.mutable_scene() = scene;
  req.set_display_name(name);
  v1::Job job;
  auto st = d.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

v1::Job get(TestDaemon& d, const std::string& id, grpc::Status* st_out = nullptr) {
  v1::GetJobRequest req;
  req.set_id(id);
  v1::Job job;
  auto st = d.stub().GetJob(TestDaemon::ctx().get(), req, &job);
  if (st_out) *st_out = st;
  return job;
}

void expect_consecutive(const std::vector<v1::Sample>& s, int64_t first) {
  for (size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(s[i].seq(), first + int64_t(i)) << "at index " << i;
    if (i > 0) {
      EXPECT_GT(s[i].t_s(), s[i - 1].t_s()) << "at seq " << s[i].seq();
    }
  }
}

TEST(Service, CreateWatchSucceedsAndResultsAreStored) {
  TempDir dir;
  TestDaemon d(dir.path() + "/a.db");
  v1::Job job = create(d, tiny_scene(), "first");
  EXPECT_EQ(job.state(), v1::QUEUED);
  EXPECT_EQ(job.id().size(), 16u);
  EXPECT_EQ(job.name(), "jobs/" + job.id());
  EXPECT_EQ(job.scene_hash().size(), 64u);
  EXPECT_EQ(job.display_name(), "first");

  Watched w = watch(d.stub(), job.id(), 1);
  ASSERT_TRUE(w.status.ok()) << w.status.error_message();
  ASSERT_GE(w.samples.size(), 5u);
  expect_consecutive(w.samples, 1);
  ASSERT_FALSE(w.jobs.empty());
  EXPECT_EQ(w.jobs.back().state(), v1::SUCCEEDED);
  EXPECT_TRUE(w.jobs.back().has_result());

  v1::Job done = get(d, job.id());
  EXPECT_EQ(done.state(), v1::SUCCEEDED);
  EXPECT_TRUE(done.has_result());
  EXPECT_EQ(done.result().particles(), 30);
  EXPECT_GT(done.result().steps(), 0);
  EXPECT_EQ(done.latest().seq(), w.samples.back().seq());
  EXPECT_TRUE(done.has_start_time());
  EXPECT_TRUE(done.has_end_time());
  EXPECT_EQ(done.scene().particles().count(), 30);

  // ListSamples returns exactly what was streamed.
  v1::ListSamplesRequest lr;
  lr.set_id(job.id());
  v1::ListSamplesResponse ls;
  ASSERT_TRUE(d.stub().ListSamples(TestDaemon::ctx().get(), lr, &ls).ok());
  ASSERT_EQ(ls.samples_size(), int(w.samples.size()));
  EXPECT_EQ(ls.next_seq(), 0);
  for (int i = 0; i < ls.samples_size(); ++i) {
    EXPECT_EQ(ls.samples(i).SerializeAsString(), w.samples[size_t(i)].SerializeAsString());
  }
  // paged ListSamples.
  lr.set_page_size(2);
  ASSERT_TRUE(d.stub().ListSamples(TestDaemon::ctx().get(), lr, &ls).ok());
  EXPECT_EQ(ls.next_seq(), 3);
  EXPECT_EQ(d.daemon().store().particles(job.id()).size(), 30u);
}

TEST(Service, CancelReachesARunningJobWithinASecond) {
  TempDir dir;
  TestDaemon d(dir.path() + "/c.db");
  v1::Job job = create(d, long_scene());
  // wait for the first live sample: the job is running in the core.
  Watched first = watch(d.stub(), job.id(), 1, 1);
  ASSERT_EQ(first.samples.size(), 1u);
  EXPECT_EQ(get(d, job.id()).state(), v1::RUNNING);

  v1::CancelJobRequest cr;
  cr.set_id(job.id());
  v1::Job resp;
  ASSERT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  v1::Job done = wait_for_state(d, job.id(), v1::CANCELLED);
  EXPECT_EQ(done.state(), v1::CANCELLED);
  // the run stopped on the cancel, far short of the scene's end time.
  const double t_last = get(d, job.id()).latest().t_s();
  EXPECT_GT(t_last, 0);
  EXPECT_LT(t_last, 0.01 * long_scene().stop().end_time_s());
  // a watcher of the cancelled job gets its samples and the final state.
  Watched after = watch(d.stub(), job.id(), 1);
  ASSERT_TRUE(after.status.ok());
  EXPECT_EQ(after.jobs.back().state(), v1::CANCELLED);
  expect_consecutive(after.samples, 1);
  // cancelling again is harmless; a finished job cannot be deleted twice.
  EXPECT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  v1::DeleteJobRequest dr;
  dr.set_id(job.id());
  v1::DeleteJobResponse dresp;
  EXPECT_TRUE(d.stub().DeleteJob(TestDaemon::ctx().get(), dr, &dresp).ok());
  EXPECT_EQ(d.stub().DeleteJob(TestDaemon::ctx().get(), dr, &dresp).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(Service, CancelOfAQueuedJobAndDeleteWhileRunning) {
  TempDir dir;
  TestDaemon d(dir.path() + "/q.db", /*workers=*/1);
  v1::Job running = create(d, long_scene());
  v1::Job queued = create(d, tiny_scene());
  ASSERT_EQ(wait_for_state(d, running.id(), v1::RUNNING).state(), v1::RUNNING);
  EXPECT_EQ(get(d, queued.id()).state(), v1::QUEUED);

  v1::DeleteJobRequest dr;
  dr.set_id(running.id());
  v1::DeleteJobResponse dresp;
  auto st = d.stub().DeleteJob(TestDaemon::ctx().get(), dr, &dresp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("RUNNING"), std::string::npos);

  v1::CancelJobRequest cr;
  cr.set_id("jobs/" + queued.id());
  v1::Job resp;
  ASSERT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  EXPECT_EQ(resp.state(), v1::CANCELLED);
  cr.set_id(running.id());
  ASSERT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  EXPECT_EQ(wait_for_state(d, running.id(), v1::CANCELLED).state(), v1::CANCELLED);
}

TEST(Service, InvalidSceneNamesTheFieldAndRange) {
  TempDir dir;
  TestDaemon d(dir.path() + "/i.db");
  v1::Scene bad = tiny_scene();
  bad.mutable_particles()->set_diameter_m(-1e-5);
  bad.mutable_stop()->set_end_time_s(0);
  v1::CreateJobRequest req;
  *req.mutable_scene() = bad;
  v1::Job job;
  auto st = d.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("particles.diameter_m: must be"), std::string::npos)
      << st.error_message();
  EXPECT_NE(st.error_message().find("stop.end_time_s"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("; "), std::string::npos) << st.error_message();

  v1::CreateJobRequest empty;
  st = d.stub().CreateJob(TestDaemon::ctx().get(), empty, &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  req.set_display_name(std::string(201, 'x'));
  *req.mutable_scene() = tiny_scene();
  st = d.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("display_name"), std::string::npos);
  // nothing was stored.
  v1::ListJobsResponse lr;
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), v1::ListJobsRequest{}, &lr).ok());
  EXPECT_EQ(lr.jobs_size(), 0);
}

TEST(Service, UnknownIdsAreNotFound) {
  TempDir dir;
  TestDaemon d(dir.path() + "/n.db");
  grpc::Status st;
  get(d, "0123456789abcdef", &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  get(d, "jobs/nonsense", &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  get(d, "", &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::CancelJobRequest cr;
  cr.set_id("0123456789abcdef");
  v1::Job j;
  EXPECT_EQ(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &j).error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::DeleteJobRequest dr;
  dr.set_id("0123456789abcdef");
  v1::DeleteJobResponse dresp;
  EXPECT_EQ(d.stub().DeleteJob(TestDaemon::ctx().get(), dr, &dresp).error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::ListSamplesRequest lr;
  lr.set_id("0123456789abcdef");
  v1::ListSamplesResponse ls;
  EXPECT_EQ(d.stub().ListSamples(TestDaemon::ctx().get(), lr, &ls).error_code(),
            grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(watch(d.stub(), "0123456789abcdef", 1).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST(Service, ListJobsPagesOverMoreThanOnePage) {
  TempDir dir;
  TestDaemon d(dir.path() + "/p.db");
  std::vector<std::string> ids;
  for (int i = 0; i < 7; ++i) ids.push_back(create(d, tiny_scene(20, 0.002)).id());
  std::vector<std::string> seen;
  v1::ListJobsRequest req;
  req.set_page_size(3);
  int pages = 0;
  while (true) {
    v1::ListJobsResponse resp;
    ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), req, &resp).ok());
    ++pages;
    for (const auto& j : resp.jobs()) {
      seen.push_back(j.id());
      EXPECT_FALSE(j.has_scene());
    }
    if (resp.next_page_token().empty()) break;
    req.set_page_token(resp.next_page_token());
  }
  EXPECT_EQ(pages, 3);
  // newest first, each job once.
  std::vector<std::string> expect(ids.rbegin(), ids.rend());
  EXPECT_EQ(seen, expect);

  req.set_page_token("garbage");
  v1::ListJobsResponse resp;
  EXPECT_EQ(d.stub().ListJobs(TestDaemon::ctx().get(), req, &resp).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  req.set_page_token("");
  req.set_page_size(1001);
  EXPECT_EQ(d.stub().ListJobs(TestDaemon::ctx().get(), req, &resp).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  // state filter: once all are done, SUCCEEDED lists all seven.
  for (const auto& id : ids) ASSERT_EQ(wait_for_state(d, id, v1::SUCCEEDED).state(), v1::SUCCEEDED);
  req.set_page_size(0);
  req.set_state(v1::SUCCEEDED);
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), req, &resp).ok());
  EXPECT_EQ(resp.jobs_size(), 7);
  req.set_state(v1::RUNNING);
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), req, &resp).ok());
  EXPECT_EQ(resp.jobs_size(), 0);
}

TEST(Service, WatchResumesFromSeqWithoutGapsOrDuplicates) {
  TempDir dir;
  TestDaemon d(dir.path() + "/w.db");
  v1::Job job = create(d, tiny_scene(30, 0.03));
  // live: drop the stream after 4 samples, resume from seq 5.
  Watched part = watch(d.stub(), job.id(), 1, 4);
  ASSERT_EQ(part.samples.size(), 4u);
  expect_consecutive(part.samples, 1);
  Watched rest = watch(d.stub(), job.id(), 5);
  ASSERT_TRUE(rest.status.ok()) << rest.status.error_message();
  ASSERT_FALSE(rest.samples.empty());
  EXPECT_EQ(rest.samples.front().seq(), 5);
  expect_consecutive(rest.samples, 5);
  EXPECT_EQ(rest.jobs.back().state(), v1::SUCCEEDED);

  // the joined stream equals a full replay of the stored samples.
  Watched full = watch(d.stub(), job.id(), 1);
  ASSERT_EQ(full.samples.size(), part.samples.size() + rest.samples.size());
  for (size_t i = 0; i < full.samples.size(); ++i) {
    const auto& s = i < 4 ? part.samples[i] : rest.samples[i - 4];
    EXPECT_EQ(full.samples[i].SerializeAsString(), s.SerializeAsString()) << "seq " << i + 1;
  }
  // replay of a finished job from the middle; past the end only the job comes.
  int64_t last = full.samples.back().seq();
  Watched tail = watch(d.stub(), job.id(), last - 1);
  ASSERT_EQ(tail.samples.size(), 2u);
  EXPECT_EQ(tail.samples[0].seq(), last - 1);
  Watched none = watch(d.stub(), job.id(), last + 1);
  EXPECT_TRUE(none.samples.empty());
  ASSERT_EQ(none.jobs.size(), 1u);
  EXPECT_EQ(none.jobs[0].state(), v1::SUCCEEDED);
}

TEST(Service, ShutdownRequeuesRunningJobsAndARestartFinishesThem) {
  TempDir dir;
  std::string db = dir.path() + "/g.db";
  std::string id;
  {
    TestDaemon d(db, 1);
    id = create(d, tiny_scene(30, 0.5)).id();
    ASSERT_EQ(watch(d.stub(), id, 1, 2).samples.size(), 2u);
    d.shutdown();
    auto job = d.daemon().store().get_job(id);
    EXPECT_EQ(job->state(), v1::QUEUED);
  }
  TestDaemon again(db, 1);
  Watched w = watch(again.stub(), id, 1);
  ASSERT_TRUE(w.status.ok()) << w.status.error_message();
  EXPECT_EQ(w.jobs.back().state(), v1::SUCCEEDED);
  expect_consecutive(w.samples, 1);
}

// ListParticles pages from page_token to the end; the particles in order and the status
// of the first failing call (OK when all pages were read).
struct ParticlePages {
  std::vector<v1::Particle> particles;
  std::vector<int> page_sizes;
  grpc::Status status;
};
ParticlePages list_particles(TestDaemon& d, const std::string& id, int page_size) {
  ParticlePages out;
  v1::ListParticlesRequest req;
  req.set_id(id);
  req.set_page_size(page_size);
  while (true) {
    v1::ListParticlesResponse resp;
    out.status = d.stub().ListParticles(TestDaemon::ctx().get(), req, &resp);
    if (!out.status.ok()) return out;
    out.page_sizes.push_back(resp.particles_size());
    for (const auto& p : resp.particles()) out.particles.push_back(p);
    if (resp.next_page_token().empty()) return out;
    req.set_page_token(resp.next_page_token());
  }
}

TEST(Service, ListParticlesReturnsTheStoredFinalParticlesInPages) {
  TempDir dir;
  TestDaemon d(dir.path() + "/lp.db");
  v1::Job job = create(d, tiny_scene());
  ASSERT_EQ(wait_for_state(d, job.id(), v1::SUCCEEDED).state(), v1::SUCCEEDED);
  auto stored = d.daemon().store().particles(job.id());
  ASSERT_EQ(stored.size(), 30u);

  // one page by default, every field as stored (bit for bit), ids ascending.
  ParticlePages all = list_particles(d, "jobs/" + job.id(), 0);
  ASSERT_TRUE(all.status.ok()) << all.status.error_message();
  EXPECT_EQ(all.page_sizes, std::vector<int>{30});
  ASSERT_EQ(all.particles.size(), stored.size());
  for (size_t i = 0; i < stored.size(); ++i) {
    const auto& p = all.particles[i];
    const auto& q = stored[i];
    EXPECT_EQ(p.id(), int64_t(i));
    EXPECT_EQ(p.id(), q.id());
    EXPECT_EQ(p.diameter_m(), q.diameter_m());
    EXPECT_GT(p.diameter_m(), 0);
    EXPECT_EQ(p.x_m(), q.x_m());
    EXPECT_EQ(p.y_m(), q.y_m());
    EXPECT_EQ(p.z_m(), q.z_m());
    EXPECT_EQ(p.vx_m_per_s(), q.vx_m_per_s());
    EXPECT_EQ(p.vy_m_per_s(), q.vy_m_per_s());
    EXPECT_EQ(p.vz_m_per_s(), q.vz_m_per_s());
  }

  // pages of 7: 7+7+7+7+2, without gaps or duplicates; an exact multiple ends cleanly.
  ParticlePages paged = list_particles(d, job.id(), 7);
  ASSERT_TRUE(paged.status.ok()) << paged.status.error_message();
  EXPECT_EQ(paged.page_sizes, (std::vector<int>{7, 7, 7, 7, 2}));
  ASSERT_EQ(paged.particles.size(), all.particles.size());
  for (size_t i = 0; i < all.particles.size(); ++i) {
    EXPECT_EQ(paged.particles[i].SerializeAsString(), all.particles[i].SerializeAsString());
  }
  EXPECT_EQ(list_particles(d, job.id(), 10).page_sizes, (std::vector<int>{10, 10, 10}));
  EXPECT_EQ(list_particles(d, job.id(), 1000000).page_sizes, std::vector<int>{30});

  // bad arguments.
  v1::ListParticlesRequest req;
  v1::ListParticlesResponse resp;
  req.set_id(job.id());
  for (int bad : {-1, 1000001}) {
    req.set_page_size(bad);
    auto st = d.stub().ListParticles(TestDaemon::ctx().get(), req, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(st.error_message().find("page_size"), std::string::npos) << st.error_message();
  }
  req.set_page_size(0);
  for (const char* bad : {"x", "-3", "12abc"}) {
    req.set_page_token(bad);
    auto st = d.stub().ListParticles(TestDaemon::ctx().get(), req, &resp);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad;
  }
  req.set_page_token("");
  req.set_id("");
  EXPECT_EQ(d.stub().ListParticles(TestDaemon::ctx().get(), req, &resp).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);

  // unknown job; a deleted one is unknown too.
  EXPECT_EQ(list_particles(d, "0123456789abcdef", 0).status.error_code(),
            grpc::StatusCode::NOT_FOUND);
  v1::DeleteJobRequest dr;
  dr.set_id(job.id());
  v1::DeleteJobResponse dresp;
  ASSERT_TRUE(d.stub().DeleteJob(TestDaemon::ctx().get(), dr, &dresp).ok());
  EXPECT_EQ(list_particles(d, job.id(), 0).status.error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST(Service, ListParticlesIsFailedPreconditionUntilTheJobEnds) {
  TempDir dir;
  TestDaemon d(dir.path() + "/lpr.db", /*workers=*/1);
  v1::Job running = create(d, long_scene());
  v1::Job queued = create(d, tiny_scene());
  ASSERT_EQ(wait_for_state(d, running.id(), v1::RUNNING).state(), v1::RUNNING);
  ASSERT_EQ(get(d, queued.id()).state(), v1::QUEUED);
  for (const auto& [id, state] :
       {std::pair{running.id(), "RUNNING"}, std::pair{queued.id(), "QUEUED"}}) {
    auto st = list_particles(d, id, 0).status;
    EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION) << id;
    EXPECT_NE(st.error_message().find(state), std::string::npos) << st.error_message();
  }
  // a job cancelled before it ran ended without particles: an empty list, not an error.
  v1::CancelJobRequest cr;
  cr.set_id(queued.id());
  v1::Job resp;
  ASSERT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  ASSERT_EQ(resp.state(), v1::CANCELLED);
  ParticlePages none = list_particles(d, queued.id(), 0);
  EXPECT_TRUE(none.status.ok()) << none.status.error_message();
  EXPECT_TRUE(none.particles.empty());
  cr.set_id(running.id());
  ASSERT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &resp).ok());
  EXPECT_EQ(wait_for_state(d, running.id(), v1::CANCELLED).state(), v1::CANCELLED);
}

TEST(Service, ListParticlesPagesStayUnderTheDefaultMessageLimit) {
  // more particles than a page holds, with no zero field (every double encoded), read by
  // a client with gRPC's default 4 MiB receive limit.
  constexpr int64_t kCount = 2 * JobServiceImpl::kMaxParticlesPerPage + 123;
  TempDir dir;
  TestDaemon d(dir.path() + "/big.db", 1, [](const v1::Scene&, RunSink&) {
    RunOutcome out;
    out.status = RunOutcome::Status::kSucceeded;
    for (int64_t i = 0; i < kCount; ++i) {
      double f = 1.0 + double(i) * 1e-7;
      v1::Particle& p = out.particles.emplace_back();
      p.set_id(i);
      p.set_diameter_m(1e-5 * f);
      p.set_x_m(-0.1 * f);
      p.set_y_m(0.2 * f);
      p.set_z_m(0.3 * f);
      p.set_vx_m_per_s(-1e-3 * f);
      p.set_vy_m_per_s(2e-3 * f);
      p.set_vz_m_per_s(-3e-3 * f);
    }
    return out;
  });
  v1::Job job = create(d, tiny_scene());
  ASSERT_EQ(wait_for_state(d, job.id(), v1::SUCCEEDED).state(), v1::SUCCEEDED);
  for (int page_size : {0, 1000000}) {
    ParticlePages all = list_particles(d, job.id(), page_size);
    ASSERT_TRUE(all.status.ok()) << all.status.error_message();
    constexpr int kMax = JobServiceImpl::kMaxParticlesPerPage;
    EXPECT_EQ(all.page_sizes, (std::vector<int>{kMax, kMax, 123}));
    ASSERT_EQ(int64_t(all.particles.size()), kCount);
    for (int64_t i = 0; i < kCount; ++i) ASSERT_EQ(all.particles[size_t(i)].id(), i);
  }
}

TEST(Service, ACoreThatThrowsFailsTheJobNotTheDaemon) {
  TempDir dir;
  TestDaemon d(dir.path() + "/f.db", 1,
               [](const v1::Scene&, RunSink&) -> RunOutcome { throw std::runtime_error("boom"); });
  v1::Job job = create(d, tiny_scene());
  Watched w = watch(d.stub(), job.id(), 1);
  ASSERT_TRUE(w.status.ok());
  EXPECT_EQ(w.jobs.back().state(), v1::FAILED);
  EXPECT_NE(w.jobs.back().error().find("boom"), std::string::npos);
  // and the daemon still serves.
  EXPECT_EQ(get(d, job.id()).state(), v1::FAILED);
}

}  // namespace
}  // namespace magfilt
