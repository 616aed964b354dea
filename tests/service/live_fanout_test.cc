// live_fanout_test.cc: sample batching and the memory/store merge of WatchJob, driven by a
// gated stand-in for run_scene so that the test decides when samples appear.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "test_daemon.h"

namespace magfilt {
namespace {

// emits `before` samples at once, waits for open(), emits `after` more and succeeds.
class Gate {
 public:
  Gate(int before, int after) : before_(before), after_(after) {}
  RunFn fn() {
    return [this](const v1::Scene&, RunSink& sink) {
      RunOutcome out;
      for (int i = 1; i <= before_; ++i) sink.on_sample(sample(i));
      {
        std::unique_lock lk(mu_);
        emitted_ = true;
        cv_.notify_all();
        while (!open_) {
          if (sink.cancel_requested()) {
            out.status = RunOutcome::Status::kCancelled;
            return out;
          }
          // the sink has no cancel event to wait on: look again every few ms.
          cv_.wait_for(lk, std::chrono::milliseconds(5));
        }
      }
      for (int i = before_ + 1; i <= before_ + after_; ++i) sink.on_sample(sample(i));
      out.status = RunOutcome::Status::kSucceeded;
      out.result.set_stop_reason("end_time");
      return out;
    };
  }
  void open() {
    std::lock_guard lk(mu_);
    open_ = true;
    cv_.notify_all();
  }
  // blocks until the first `before` samples are out (bounded by kWaitBoundS).
  bool wait_emitted() {
    std::unique_lock lk(mu_);
    return cv_.wait_for(lk, std::chrono::milliseconds(int64_t(kWaitBoundS * 1000)),
                        [&] { return emitted_; });
  }

 private:
  static v1::Sample sample(int i) {
    v1::Sample s;
    s.set_t_s(1e-3 * i);
    s.set_step(i);
    return s;
  }
  int before_, after_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool open_ = false;
  bool emitted_ = false;
};

v1::Job create(TestDaemon& d) {
  v1::CreateJobRequest req;
  *req.mutable_scene() = tiny_scene();
  v1::Job job;
  EXPECT_TRUE(d.stub().CreateJob(TestDaemon::ctx().get(), req, &job).ok());
  return job;
}

TEST(LiveFanout, SamplesAreCommittedInBatchesAndAtTheEnd) {
  TempDir dir;
  Gate gate(100, 10);
  TestDaemon d(dir.path() + "/b.db", 1, gate.fn());
  v1::Job job = create(d);
  ASSERT_TRUE(gate.wait_emitted());
  // 100 samples within far less than 0.5 s: one full batch of 64 is committed, the rest
  // is live only (GetJob's latest comes from memory).
  EXPECT_EQ(d.daemon().store().max_seq(job.id()), 64);
  v1::GetJobRequest gr;
  gr.set_id(job.id());
  v1::Job live;
  ASSERT_TRUE(d.stub().GetJob(TestDaemon::ctx().get(), gr, &live).ok());
  EXPECT_EQ(live.latest().seq(), 100);
  EXPECT_EQ(live.state(), v1::RUNNING);
  // ListSamples sees the live ones too, paged across the store/memory boundary.
  v1::ListSamplesRequest lr;
  lr.set_id(job.id());
  lr.set_from_seq(60);
  lr.set_page_size(30);
  v1::ListSamplesResponse ls;
  ASSERT_TRUE(d.stub().ListSamples(TestDaemon::ctx().get(), lr, &ls).ok());
  ASSERT_EQ(ls.samples_size(), 30);
  for (int i = 0; i < 30; ++i) EXPECT_EQ(ls.samples(i).seq(), 60 + i);
  EXPECT_EQ(ls.next_seq(), 90);
  lr.set_from_seq(90);
  ASSERT_TRUE(d.stub().ListSamples(TestDaemon::ctx().get(), lr, &ls).ok());
  EXPECT_EQ(ls.samples_size(), 11);
  EXPECT_EQ(ls.next_seq(), 0);
  gate.open();
  ASSERT_EQ(wait_for_state(d, job.id(), v1::SUCCEEDED).state(), v1::SUCCEEDED);
  // the end of the job flushes the rest.
  EXPECT_EQ(d.daemon().store().max_seq(job.id()), 110);
}

TEST(LiveFanout, ALateWatcherGetsStoredThenLiveSamplesWithoutGaps) {
  TempDir dir;
  // more samples than the channel keeps in memory once committed.
  Gate gate(1000, 50);
  TestDaemon d(dir.path() + "/l.db", 1, gate.fn());
  v1::Job job = create(d);
  ASSERT_TRUE(gate.wait_emitted());

  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(int64_t(kWaitBoundS * 1000)));
  v1::WatchJobRequest req;
  req.set_id(job.id());
  req.set_from_seq(1);
  auto reader = d.stub().WatchJob(&ctx, req);
  std::vector<int64_t> seqs;
  std::vector<v1::JobState> states;
  v1::WatchJobEvent ev;
  bool opened = false;
  while (reader->Read(&ev)) {
    if (ev.has_sample()) seqs.push_back(ev.sample().seq());
    if (ev.has_job()) states.push_back(ev.job().state());
    // let the job go on once the watcher has caught up with everything emitted so far.
    if (!opened && seqs.size() == 1000) {
      gate.open();
      opened = true;
    }
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(seqs.size(), 1050u);
  for (size_t i = 0; i < seqs.size(); ++i) ASSERT_EQ(seqs[i], int64_t(i + 1));
  ASSERT_GE(states.size(), 2u);
  EXPECT_EQ(states.front(), v1::RUNNING);
  EXPECT_EQ(states.back(), v1::SUCCEEDED);
}

TEST(LiveFanout, WatchersOfARunningJobAreToldToReconnectOnShutdown) {
  TempDir dir;
  Gate gate(5, 0);
  TestDaemon d(dir.path() + "/s.db", 1, gate.fn());
  v1::Job job = create(d);
  ASSERT_TRUE(gate.wait_emitted());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(int64_t(kWaitBoundS * 1000)));
  v1::WatchJobRequest req;
  req.set_id(job.id());
  auto reader = d.stub().WatchJob(&ctx, req);
  v1::WatchJobEvent ev;
  int samples = 0;
  while (samples < 5 && reader->Read(&ev)) samples += ev.has_sample();
  ASSERT_EQ(samples, 5);
  std::thread stopper([&] { d.shutdown(); });
  while (reader->Read(&ev)) {
  }
  auto st = reader->Finish();
  stopper.join();
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  // interrupted, not cancelled: back in the queue for the next start.
  EXPECT_EQ(d.daemon().store().get_job(job.id())->state(), v1::QUEUED);
}

}  // namespace
}  // namespace magfilt
