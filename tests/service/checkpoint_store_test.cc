// checkpoint_store_test.cc: checkpoints in the job store: written with the samples in one
// transaction, samples beyond the checkpoint dropped when the job runs again, resume
// counts, and the attempts cap (a job that crashed the daemon max_attempts runs in a row
// without a new checkpoint FAILS instead of running again).
#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include "server/job_store.h"
#include "test_util.h"

namespace magfilt {
namespace {

v1::Sample sample(int64_t seq) {
  v1::Sample s;
  s.set_seq(seq);
  s.set_t_s(1e-3 * double(seq));
  s.set_step(10 * seq);
  return s;
}

std::vector<v1::Sample> samples(int64_t from, int64_t to) {
  std::vector<v1::Sample> out;
  for (int64_t k = from; k <= to; ++k) out.push_back(sample(k));
  return out;
}

constexpr const char* kId = "00000000000000e1";

TEST(CheckpointStore, SamplesBeyondTheCheckpointAreDroppedOnRestart) {
  TempDir dir;
  const std::string path = dir.path() + "/c.db";
  const std::string bytes("\x01\x00\x02binary", 9);
  {
    JobStore store(path);
    store.insert_job(new_job(kId), "{}");
    ASSERT_TRUE(store.mark_running(kId, now_us()));
    store.append_samples(kId, samples(1, 3));
    // samples 4, 5 and the checkpoint after 5 in one transaction
    store.save_checkpoint(kId, samples(4, 5), {bytes, 50, 5e-3, 5});
    store.append_samples(kId, samples(6, 8));
    auto job = store.get_job(kId);
    EXPECT_EQ(job->checkpoint_step(), 50);
    EXPECT_EQ(job->checkpoint_bytes(), 9);
    EXPECT_DOUBLE_EQ(job->checkpoint_t_s(), 5e-3);
    // killed here: samples 6..8 are beyond the checkpoint
  }
  JobStore store(path);
  EXPECT_EQ(store.recovered_on_open(), std::vector<std::string>{kId});
  EXPECT_EQ(store.max_seq(kId), 5);
  auto ck = store.checkpoint(kId);
  ASSERT_TRUE(ck);
  EXPECT_EQ(ck->bytes, bytes);  // a BLOB, embedded zero bytes included
  EXPECT_EQ(ck->seq, 5);
  EXPECT_EQ(ck->step, 50);
  ASSERT_TRUE(store.mark_running(kId, now_us()));
  EXPECT_EQ(store.max_seq(kId), 5);
  store.mark_resumed(kId, 50, 5e-3);
  auto job = store.get_job(kId);
  EXPECT_EQ(job->attempts(), 2);
  EXPECT_EQ(job->resumes(), 1);
  EXPECT_EQ(job->resumed_from_step(), 50);
  EXPECT_EQ(job->steps_saved(), 50);
  // graceful stop: back to QUEUED, samples beyond the checkpoint dropped, no crash counted
  store.append_samples(kId, samples(6, 7));
  ASSERT_TRUE(store.requeue(kId));
  EXPECT_EQ(store.max_seq(kId), 5);
  // a rejected checkpoint: gone with every sample
  ASSERT_TRUE(store.mark_running(kId, now_us()));
  store.drop_checkpoint(kId);
  EXPECT_FALSE(store.checkpoint(kId));
  EXPECT_EQ(store.max_seq(kId), 0);
  // the final state drops the checkpoint
  store.save_checkpoint(kId, samples(1, 2), {bytes, 20, 2e-3, 2});
  store.finish_job(kId, v1::SUCCEEDED, "", nullptr, {}, now_us());
  EXPECT_FALSE(store.checkpoint(kId));
  EXPECT_EQ(store.get_job(kId)->checkpoint_bytes(), 0);
  EXPECT_EQ(store.max_seq(kId), 2);
}

// open the store (a daemon start), run the job, die without a checkpoint
void crash_once(const std::string& path, int max_attempts, bool checkpoint) {
  JobStore store(path, JobStore::kDefaultReaders, max_attempts);
  if (!store.mark_running(kId, now_us())) return;
  if (checkpoint) store.save_checkpoint(kId, {}, {"x", 1, 1e-3, 0});
}

TEST(CheckpointStore, AJobThatCrashesTheDaemonMaxAttemptsTimesFails) {
  TempDir dir;
  const std::string path = dir.path() + "/a.db";
  {
    JobStore store(path);
    store.insert_job(new_job(kId), "{}");
  }
  // two crashes without progress, one with a checkpoint (progress: the count restarts),
  // then three without: FAILED at the third
  crash_once(path, 3, false);
  crash_once(path, 3, false);
  crash_once(path, 3, true);
  crash_once(path, 3, false);
  crash_once(path, 3, false);
  {
    JobStore store(path, JobStore::kDefaultReaders, 3);
    EXPECT_TRUE(store.crashed_on_open().empty());
    EXPECT_EQ(store.get_job(kId)->state(), v1::QUEUED);
    ASSERT_TRUE(store.mark_running(kId, now_us()));
  }
  JobStore store(path, JobStore::kDefaultReaders, 3);
  EXPECT_EQ(store.crashed_on_open(), std::vector<std::string>{kId});
  auto job = store.get_job(kId);
  EXPECT_EQ(job->state(), v1::FAILED);
  EXPECT_NE(job->error().find("crashed the daemon 3 times"), std::string::npos) << job->error();
  EXPECT_EQ(job->attempts(), 6);
  EXPECT_FALSE(store.checkpoint(kId));
  EXPECT_TRUE(store.queued_ids().empty());
}

TEST(CheckpointStore, GracefulStopsAreNoCrashes) {
  TempDir dir;
  const std::string path = dir.path() + "/g.db";
  JobStore store(path, JobStore::kDefaultReaders, 1);
  store.insert_job(new_job(kId), "{}");
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(store.mark_running(kId, now_us()));
    ASSERT_TRUE(store.requeue(kId));
  }
  EXPECT_EQ(store.get_job(kId)->state(), v1::QUEUED);
  EXPECT_EQ(store.get_job(kId)->attempts(), 3);
}

}  // namespace
}  // namespace magfilt
