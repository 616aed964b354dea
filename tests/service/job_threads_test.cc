// job_threads_test.cc: the threads a daemon job runs on. A job alone gets numerics.threads
// as magfilt-sim does (up to the cores), one that starts beside another gets the cores
// left, and numerics.threads_fixed gets the static share cores / workers; ExplainScene
// says so.
#include <gtest/gtest.h>

#include "server/job_threads.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

TEST(JobThreads, AJobAloneGetsItsRequestedThreadsUpToTheCores) {
  // 2 workers on 2 cores, nothing else running: as magfilt-sim on the same machine
  EXPECT_EQ(job_threads(2, job_run_options(false, 2, 1, 2)), 2);
  EXPECT_EQ(job_threads(2, RunOptions{1, 2, {}}), 2);  // magfilt-sim's options
  EXPECT_EQ(job_threads(8, job_run_options(false, 4, 1, 6)), 6);
  EXPECT_EQ(job_threads(1, job_run_options(false, 2, 1, 2)), 1);
}

TEST(JobThreads, AJobBesideOthersGetsItsShareOfTheCores) {
  EXPECT_EQ(job_threads(2, job_run_options(false, 2, 2, 2)), 1);
  EXPECT_EQ(job_threads(4, job_run_options(false, 4, 2, 8)), 4);
  EXPECT_EQ(job_threads(4, job_run_options(false, 4, 3, 8)), 2);
  // never more jobs than workers, never fewer than one
  EXPECT_EQ(job_run_options(false, 2, 5, 8).jobs, 2);
  EXPECT_EQ(job_run_options(false, 2, 0, 8).jobs, 1);
}

TEST(JobThreads, FixedThreadsGetTheStaticShareOfCoresPerWorker) {
  // a fixed job steps on its pool whatever starts later: jobs x threads <= cores
  EXPECT_EQ(job_threads(2, job_run_options(true, 2, 1, 2)), 1);
  EXPECT_EQ(job_threads(4, job_run_options(true, 2, 1, 8)), 4);
  EXPECT_EQ(job_threads(2, job_run_options(true, 1, 1, 2)), 2);
}

TEST(JobThreads, ResumeBytesAreCarriedToTheRun) {
  const std::string bytes = "checkpoint";
  EXPECT_EQ(job_run_options(false, 1, 1, 1, bytes).resume, bytes);
  EXPECT_TRUE(job_run_options(false, 1, 1, 1).resume.empty());
}

v1::Job submit(TestDaemon& d, const v1::Scene& scene) {
  v1::CreateJobRequest req;
  *req.mutable_scene() = scene;
  req.set_recompute(true);
  v1::Job job;
  auto st = d.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

// the run reports its thread choice in the result's metrics only when it had a pool of
// more than one thread (core/api.cc)
bool ran_on_a_pool(const v1::Job& job) {
  return job.result().metrics().count("threads_choices") > 0;
}

TEST(JobThreads, ADaemonJobAloneRunsOnAPoolAsMagfiltSimDoes) {
  TempDir dir;
  TestDaemon d(dir.path() + "/t.db", /*workers=*/2, nullptr, /*cores=*/2);
  v1::Scene scene = tiny_scene(30, 0.005);
  scene.mutable_numerics()->set_threads(2);
  const v1::Job done = wait_for_state(d, submit(d, scene).id(), v1::SUCCEEDED);
  ASSERT_EQ(done.state(), v1::SUCCEEDED) << done.error();
  EXPECT_TRUE(ran_on_a_pool(done));

  // on one thread (the scene as it was): the same physics to the bit
  scene.mutable_numerics()->set_threads(1);
  const v1::Job one = wait_for_state(d, submit(d, scene).id(), v1::SUCCEEDED);
  ASSERT_EQ(one.state(), v1::SUCCEEDED) << one.error();
  EXPECT_FALSE(ran_on_a_pool(one));
  EXPECT_EQ(one.result().steps(), done.result().steps());
  EXPECT_EQ(one.result().cake_porosity(), done.result().cake_porosity());
  EXPECT_EQ(one.result().specific_filtrate_m3_per_m2(),
            done.result().specific_filtrate_m3_per_m2());
}

TEST(JobThreads, AJobStartedBesideARunningOneStepsOnTheCoreLeft) {
  TempDir dir;
  TestDaemon d(dir.path() + "/t.db", /*workers=*/2, nullptr, /*cores=*/2);
  const std::string busy = submit(d, long_scene()).id();
  ASSERT_EQ(wait_for_state(d, busy, v1::RUNNING).state(), v1::RUNNING);
  v1::Scene scene = tiny_scene(30, 0.005);
  scene.mutable_numerics()->set_threads(2);
  const v1::Job done = wait_for_state(d, submit(d, scene).id(), v1::SUCCEEDED);
  ASSERT_EQ(done.state(), v1::SUCCEEDED) << done.error();
  EXPECT_FALSE(ran_on_a_pool(done));
  v1::CancelJobRequest cr;
  cr.set_id(busy);
  v1::Job cancelled;
  EXPECT_TRUE(d.stub().CancelJob(TestDaemon::ctx().get(), cr, &cancelled).ok());
  EXPECT_EQ(wait_for_state(d, busy, v1::CANCELLED).state(), v1::CANCELLED);
}

std::string explain(TestDaemon& d, const v1::Scene& scene) {
  v1::ExplainSceneRequest req;
  *req.mutable_scene() = scene;
  v1::ExplainSceneResponse resp;
  auto st = d.stub().ExplainScene(TestDaemon::ctx().get(), req, &resp);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return resp.text();
}

TEST(JobThreads, ExplainSaysTheThreadsAJobGetsOnThisDaemon) {
  TempDir dir;
  TestDaemon d(dir.path() + "/t.db", /*workers=*/2, nullptr, /*cores=*/2);
  v1::Scene scene = tiny_scene(30, 0.005);
  scene.mutable_numerics()->set_threads(2);
  const std::string adaptive = explain(d, scene);
  EXPECT_NE(adaptive.find("threads: 2 (numerics.threads 2"), std::string::npos) << adaptive;
  scene.mutable_numerics()->set_threads_fixed(true);
  const std::string fixed = explain(d, scene);
  EXPECT_NE(fixed.find("threads: 1 (numerics.threads 2"), std::string::npos) << fixed;
}

}  // namespace
}  // namespace magfilt
