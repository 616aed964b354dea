// failure_test.cc: a job that meets a full database fails with the reason, alone: the
// daemon keeps answering, and the next job runs. The database is capped with SQLite's
// max_page_count (magfiltd --max-db-mib), which fails writes exactly like a full disk.
#include <sqlite3.h>

#include <gtest/gtest.h>

#include "test_daemon.h"

namespace magfilt {
namespace {

int64_t db_bytes(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT page_count * page_size FROM pragma_page_count, pragma_page_size",
                     -1, &st, nullptr);
  int64_t n = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

v1::Job create(TestDaemon& d, const v1::Scene& scene) {
  v1::CreateJobRequest req;
  *req.mutable_scene() = scene;
  v1::Job job;
  auto st = d.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

v1::Job wait_final(TestDaemon& d, const std::string& id, double timeout_s) {
  v1::Job job;
  auto until =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(int64_t(timeout_s * 1e3));
  while (std::chrono::steady_clock::now() < until) {
    v1::GetJobRequest req;
    req.set_id(id);
    auto st = d.stub().GetJob(TestDaemon::ctx().get(), req, &job);
    EXPECT_TRUE(st.ok()) << st.error_message();
    if (job.state() == v1::SUCCEEDED || job.state() == v1::FAILED || job.state() == v1::CANCELLED)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return job;
}

TEST(Failure, AFullDatabaseFailsTheJobNotTheDaemon) {
  TempDir dir;
  std::string path = dir.path() + "/full.db";
  TestDaemon d(path, 1);
  // room for ~128 KiB more: a small job's samples and particles fit, the final rows of
  // 4000 particles (~80 bytes each, ~320 KB) do not.
  const int64_t cap = db_bytes(path) + 128 * 1024;
  d.daemon().store().set_max_bytes(cap);

  v1::Scene big = tiny_scene(4000, 1.0);
  big.mutable_domain()->set_lx_m(4e-4);
  big.mutable_domain()->set_ly_m(4e-4);
  big.mutable_stop()->set_max_steps(3);
  v1::Job a = create(d, big);
  v1::Job done_a = wait_final(d, a.id(), 60);
  ASSERT_EQ(done_a.state(), v1::FAILED) << done_a.error();
  EXPECT_NE(done_a.error().find("storage error while storing the result (4000 particles)"),
            std::string::npos)
      << done_a.error();
  EXPECT_NE(done_a.error().find("full"), std::string::npos) << done_a.error();
  EXPECT_LE(db_bytes(path), cap);

  // the daemon still answers, and a job that fits runs to the end.
  v1::ListJobsRequest lr;
  v1::ListJobsResponse lresp;
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), lr, &lresp).ok());
  EXPECT_EQ(lresp.jobs_size(), 1);
  v1::Job b = create(d, tiny_scene(30, 0.005));
  v1::Job done_b = wait_final(d, b.id(), 60);
  EXPECT_EQ(done_b.state(), v1::SUCCEEDED) << done_b.error();
  v1::ListParticlesRequest pr;
  pr.set_id(b.id());
  v1::ListParticlesResponse presp;
  ASSERT_TRUE(d.stub().ListParticles(TestDaemon::ctx().get(), pr, &presp).ok());
  EXPECT_EQ(presp.particles_size(), 30);
}

TEST(Failure, SamplesThatDoNotFitFailTheJobWithTheReason) {
  TempDir dir;
  std::string path = dir.path() + "/samples.db";
  TestDaemon d(path, 1);
  // a cap the first batches of samples of a long run exceed (~120 bytes a sample row).
  d.daemon().store().set_max_bytes(db_bytes(path) + 16 * 1024);
  v1::Scene s = long_scene();
  s.mutable_stop()->set_end_time_s(5);
  s.mutable_numerics()->set_sample_interval_s(1e-5);
  v1::Job a = create(d, s);
  v1::Job done = wait_final(d, a.id(), 60);
  ASSERT_EQ(done.state(), v1::FAILED) << done.error();
  EXPECT_NE(done.error().find("storage error while the job ran"), std::string::npos)
      << done.error();
  // reads go on.
  v1::ListSamplesRequest sr;
  sr.set_id(a.id());
  v1::ListSamplesResponse sresp;
  EXPECT_TRUE(d.stub().ListSamples(TestDaemon::ctx().get(), sr, &sresp).ok());
}

}  // namespace
}  // namespace magfilt
