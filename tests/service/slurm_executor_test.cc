// slurm_executor_test.cc: the Slurm executor against fake sbatch / squeue / scontrol /
// scancel scripts first on PATH (their answers are files the test writes): the state
// mapping, sbatch refusing, squeue unreachable, a half-written samples file, cancel,
// arrays, and a restart that re-attaches without submitting again.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <google/protobuf/util/time_util.h>
#include <gtest/gtest.h>

#include "io/csv.h"
#include "io/proto_json.h"
#include "server/job_hub.h"
#include "server/job_store.h"
#include "server/slurm_executor.h"
#include "test_util.h"

namespace magfilt {
namespace {
namespace fs = std::filesystem;

void write(const std::string& path, const std::string& text, bool append = false) {
  std::ofstream out(path, append ? std::ios::app : std::ios::trunc);
  out << text;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

v1::Sample sample(int64_t seq) {
  v1::Sample s;
  s.set_seq(seq);
  s.set_t_s(0.01 * double(seq) + 1e-17);
  s.set_step(100 * seq);
  s.set_cake_height_m(1.0 / 3.0 * 1e-5 * double(seq));
  s.set_cake_porosity(0.4426);
  s.set_cake_particles(seq);
  return s;
}

class SlurmExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_ = tmp_.path() + "/fake";
    bin_ = tmp_.path() + "/bin";
    work_ = tmp_.path() + "/work";
    fs::create_directories(fake_);
    fs::create_directories(bin_);
    auto script = [&](const std::string& name, const std::string& body) {
      write(bin_ + "/" + name, "#!/bin/bash\nF=" + fake_ + "\n" + body);
      fs::permissions(bin_ + "/" + name, fs::perms::owner_all);
    };
    // sbatch: logs its arguments; refuses with the text of sbatch_fail; else the next id.
    script("sbatch",
           "echo \"$*\" >>$F/sbatch.log\n"
           "if [[ -f $F/sbatch_fail ]]; then cat $F/sbatch_fail >&2; exit 1; fi\n"
           "n=$(( $(cat $F/next 2>/dev/null || echo 0) + 1 )); echo $n >$F/next; echo $n\n");
    script("squeue",
           "if [[ -f $F/squeue_fail ]]; then echo 'squeue: error: Unable to contact slurm "
           "controller (connect failure)' >&2; exit 1; fi\n"
           "cat $F/squeue.out 2>/dev/null; exit 0\n");
    script("scontrol",
           "id=${@: -1}\n"
           "if [[ -f $F/scontrol_$id ]]; then cat $F/scontrol_$id; exit 0; fi\n"
           "echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1\n");
    script("scancel", "echo \"$*\" >>$F/scancel.log\n");
    old_path_ = std::getenv("PATH");
    setenv("PATH", (bin_ + ":" + old_path_).c_str(), 1);
    store_ = std::make_unique<JobStore>(tmp_.path() + "/db.sqlite");
    opts_.workdir = work_;
    opts_.sim_path = "/nonexistent/magfilt-sim";
    opts_.partition = "batch";
    opts_.array_throttle = 3;
    ex_ = std::make_unique<SlurmExecutor>(*store_, hub_, opts_);
  }
  void TearDown() override {
    ex_.reset();
    setenv("PATH", old_path_.c_str(), 1);
  }

  std::string add_job(const std::string& id, const std::string& study = "") {
    v1::Job j;
    j.set_id(id);
    j.set_display_name("job " + id);
    j.set_scene_hash("h");
    j.set_code_version("test");
    j.set_executor("slurm");
    j.set_study_id(study);
    *j.mutable_create_time() = google::protobuf::util::TimeUtil::MicrosecondsToTimestamp(now_us());
    store_->insert_job(j, io::canonical_json(tiny_scene()));
    return id;
  }
  v1::Job job(const std::string& id) {
    return *store_->get_job(id, {.scene = false, .result = true, .latest = true});
  }
  std::string dir(const std::string& id) { return work_ + "/jobs/" + id; }
  void squeue(const std::string& out) { write(fake_ + "/squeue.out", out); }
  void samples(const std::string& id, int from, int to, bool header) {
    std::string t = header ? io::samples_csv_header() : "";
    for (int i = from; i <= to; ++i) t += io::samples_csv_row(sample(i));
    write(dir(id) + "/samples.csv", t, !header);
  }
  // the job's directory as magfilt-sim leaves it after a normal end.
  void finished_dir(const std::string& id) {
    v1::Result r;
    r.set_stop_reason("end_time");
    r.set_t_end_s(0.02);
    r.set_particles(2);
    write(dir(id) + "/result.json", io::to_json(r, true));
    v1::Particle p;
    std::string pc = io::particles_csv_header();
    for (int i = 0; i < 2; ++i) {
      p.set_id(i);
      p.set_diameter_m(1e-5);
      p.set_z_m(0.1 + i);
      pc += io::particles_csv_row(p);
    }
    write(dir(id) + "/particles.csv", pc);
    write(dir(id) + "/exit_status", "0\n");
  }

  TempDir tmp_;
  std::string fake_, bin_, work_, old_path_;
  std::unique_ptr<JobStore> store_;
  JobHub hub_;
  SlurmOptions opts_;
  std::unique_ptr<SlurmExecutor> ex_;
};

TEST_F(SlurmExecutorTest, MapsPendingRunningCompletedAndImportsEverything) {
  auto id = add_job("a000000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  // one sbatch with the configured options, the job QUEUED with its Slurm id.
  std::string log = slurp(fake_ + "/sbatch.log");
  EXPECT_NE(log.find("--partition=batch"), std::string::npos) << log;
  EXPECT_NE(log.find("--cpus-per-task=1"), std::string::npos) << log;
  EXPECT_NE(log.find("--time=10"), std::string::npos) << log;
  EXPECT_EQ(log.find("--array"), std::string::npos) << log;
  EXPECT_NE(slurp(dir(id) + "/job.sh").find("/nonexistent/magfilt-sim"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir(id) + "/scene.json"));
  EXPECT_EQ(job(id).slurm_job_id(), "1");

  squeue("1|PENDING||Priority\n");
  ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::QUEUED);

  squeue("1|RUNNING|node7|None\n");
  samples(id, 1, 3, true);
  ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::RUNNING);
  EXPECT_EQ(job(id).node(), "node7");
  EXPECT_EQ(store_->max_seq(id), 3);
  auto ch = hub_.find(id);
  ASSERT_TRUE(ch);
  EXPECT_EQ(ch->latest()->seq(), 3);

  squeue("");
  samples(id, 4, 5, false);
  finished_dir(id);
  write(fake_ + "/scontrol_1",
        "JobId=1 JobName=magfilt JobState=COMPLETED Reason=None ExitCode=0:0 NodeList=node7\n");
  ex_->poll_once();
  auto j = job(id);
  EXPECT_EQ(j.state(), v1::SUCCEEDED) << j.error();
  EXPECT_EQ(j.result().stop_reason(), "end_time");
  EXPECT_EQ(store_->particles(id).size(), 2u);
  auto rows = store_->samples(id, 1, 100);
  ASSERT_EQ(rows.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    // the file's text gives back the exact doubles.
    EXPECT_EQ(rows[size_t(i)].SerializeAsString(), sample(i + 1).SerializeAsString());
  }
  EXPECT_FALSE(hub_.find(id));  // final: the channel is gone
}

TEST_F(SlurmExecutorTest, TimeoutNodeFailAndOutsideCancelEndFailedWithSlurmsReason) {
  struct Case {
    std::string state, reason, expect;
  } cases[] = {{"TIMEOUT", "TimeLimit", "over its --time limit"},
               {"NODE_FAIL", "NodeDown", "its node failed"},
               {"OUT_OF_MEMORY", "OutOfMemory", "over its memory limit"},
               {"CANCELLED", "None", "cancelled outside magfilt"}};
  int n = 0;
  for (const auto& c : cases) {
    std::string id = "b00000000000000" + std::to_string(++n);
    add_job(id);
    ex_->enqueue(id);
    ex_->poll_once();
    std::string sid = job(id).slurm_job_id();
    squeue(sid + "|RUNNING|node1|None\n");
    ex_->poll_once();
    ASSERT_EQ(job(id).state(), v1::RUNNING);
    squeue("");
    write(fake_ + "/scontrol_" + sid,
          "JobId=" + sid + " JobState=" + c.state + " Reason=" + c.reason + " ExitCode=0:15\n");
    ex_->poll_once();
    auto j = job(id);
    EXPECT_EQ(j.state(), v1::FAILED) << c.state;
    EXPECT_NE(j.error().find(c.state), std::string::npos) << j.error();
    EXPECT_NE(j.error().find(c.expect), std::string::npos) << j.error();
    if (c.reason != "None") {
      EXPECT_NE(j.error().find(c.reason), std::string::npos) << j.error();
    }
  }
}

TEST_F(SlurmExecutorTest, RunTimeFailureCarriesMagfiltSimsError) {
  auto id = add_job("c000000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("");
  write(dir(id) + "/exit_status", "1\n");
  write(dir(id) + "/sim.err", "t=0 s ...\nmagfilt-sim: FAILED: overlap 0.31 d exceeds 0.05\n");
  write(fake_ + "/scontrol_1", "JobId=1 JobState=FAILED Reason=NonZeroExitCode ExitCode=1:0\n");
  ex_->poll_once();
  auto j = job(id);
  EXPECT_EQ(j.state(), v1::FAILED);
  EXPECT_NE(j.error().find("NonZeroExitCode"), std::string::npos) << j.error();
  EXPECT_NE(j.error().find("magfilt-sim: FAILED: overlap 0.31 d"), std::string::npos) << j.error();
}

TEST_F(SlurmExecutorTest, SbatchRefusingFailsTheJobWithItsMessage) {
  write(fake_ + "/sbatch_fail",
        "sbatch: error: Batch job submission failed: Invalid partition name specified\n");
  auto id = add_job("d000000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  auto j = job(id);
  EXPECT_EQ(j.state(), v1::FAILED);
  EXPECT_NE(j.error().find("sbatch refused the job"), std::string::npos) << j.error();
  EXPECT_NE(j.error().find("Invalid partition name specified"), std::string::npos) << j.error();
  EXPECT_TRUE(j.slurm_job_id().empty());
}

TEST_F(SlurmExecutorTest, SqueueUnreachableKeepsStatesAndStillImportsSamples) {
  auto id = add_job("e000000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("1|RUNNING|node2|None\n");
  ex_->poll_once();
  ASSERT_EQ(job(id).state(), v1::RUNNING);
  write(fake_ + "/squeue_fail", "");
  samples(id, 1, 2, true);
  // scontrol knows nothing either: without squeue the job must not be taken for ended.
  for (int i = 0; i < 5; ++i) ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::RUNNING);
  EXPECT_EQ(store_->max_seq(id), 2);
  fs::remove(fake_ + "/squeue_fail");
  ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::RUNNING);
}

TEST_F(SlurmExecutorTest, HalfWrittenSampleLineWaitsForItsNewline) {
  auto id = add_job("f000000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("1|RUNNING|node3|None\n");
  std::string row3 = io::samples_csv_row(sample(3));
  samples(id, 1, 2, true);
  write(dir(id) + "/samples.csv", row3.substr(0, row3.size() / 2), true);
  ex_->poll_once();
  EXPECT_EQ(store_->max_seq(id), 2);
  write(dir(id) + "/samples.csv", row3.substr(row3.size() / 2), true);
  ex_->poll_once();
  auto rows = store_->samples(id, 1, 100);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].SerializeAsString(), sample(3).SerializeAsString());
}

TEST_F(SlurmExecutorTest, RestartReattachesWithoutResubmittingOrDuplicating) {
  auto id = add_job("a100000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("1|RUNNING|node4|None\n");
  samples(id, 1, 2, true);
  ex_->poll_once();
  ASSERT_EQ(store_->max_seq(id), 2);
  // the daemon dies; a new one opens the same database.
  ex_.reset();
  store_.reset();
  store_ = std::make_unique<JobStore>(tmp_.path() + "/db.sqlite");
  EXPECT_TRUE(store_->recovered_on_open().empty());  // Slurm jobs are not re-queued
  EXPECT_EQ(job(id).state(), v1::RUNNING);
  EXPECT_EQ(store_->max_seq(id), 2);
  ex_ = std::make_unique<SlurmExecutor>(*store_, hub_, opts_);
  ex_->attach();
  samples(id, 3, 4, false);
  ex_->poll_once();
  squeue("");
  finished_dir(id);
  write(fake_ + "/scontrol_1", "JobId=1 JobState=COMPLETED Reason=None ExitCode=0:0\n");
  ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::SUCCEEDED) << job(id).error();
  auto rows = store_->samples(id, 1, 100);
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[size_t(i)].seq(), i + 1);
  // one sbatch in all.
  std::string log = slurp(fake_ + "/sbatch.log");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
}

TEST_F(SlurmExecutorTest, CancelRunsScancelAndEndsCancelled) {
  auto id = add_job("a200000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("1|RUNNING|node5|None\n");
  ex_->poll_once();
  EXPECT_EQ(ex_->cancel(id), JobExecutor::CancelResult::kSignalled);
  ex_->poll_once();
  EXPECT_EQ(slurp(fake_ + "/scancel.log"), "1\n");
  squeue("");
  write(fake_ + "/scontrol_1", "JobId=1 JobState=CANCELLED Reason=None ExitCode=0:15\n");
  ex_->poll_once();
  EXPECT_EQ(job(id).state(), v1::CANCELLED);
  EXPECT_TRUE(job(id).error().empty());
  // not yet submitted: cancelled at once, nothing reaches Slurm.
  auto id2 = add_job("a200000000000002");
  ex_->enqueue(id2);
  EXPECT_EQ(ex_->cancel(id2), JobExecutor::CancelResult::kDequeued);
  EXPECT_EQ(job(id2).state(), v1::CANCELLED);
  ex_->poll_once();
  std::string log = slurp(fake_ + "/sbatch.log");
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
}

TEST_F(SlurmExecutorTest, StudyIsOneThrottledArray) {
  auto a = add_job("a300000000000001", "5000000000000001");
  auto b = add_job("a300000000000002", "5000000000000001");
  ex_->enqueue_study("5000000000000001", {a, b});
  ex_->poll_once();
  std::string log = slurp(fake_ + "/sbatch.log");
  EXPECT_NE(log.find("--array=0-1%3"), std::string::npos) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_EQ(job(a).slurm_job_id(), "1_0");
  EXPECT_EQ(job(b).slurm_job_id(), "1_1");
  squeue("1_1|PENDING||JobArrayTaskLimit\n1_0|RUNNING|node6|None\n");
  ex_->poll_once();
  EXPECT_EQ(job(a).state(), v1::RUNNING);
  EXPECT_EQ(job(b).state(), v1::QUEUED);
}

TEST_F(SlurmExecutorTest, ImportsALargeSamplesFileOnceAndPrintsItsCost) {
  auto id = add_job("a400000000000001");
  ex_->enqueue(id);
  ex_->poll_once();
  squeue("1|RUNNING|node8|None\n");
  constexpr int kN = 20000;
  samples(id, 1, kN, true);
  auto t0 = std::chrono::steady_clock::now();
  ex_->poll_once();
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(store_->max_seq(id), kN);
  EXPECT_EQ(store_->samples(id, 1, kN + 1).size(), size_t(kN));
  // a measurement for docs/scaling.md, not a check.
  std::printf("import overhead: %d samples in %.3f s, %.2f us per sample\n", kN, s, s / kN * 1e6);
}

}  // namespace
}  // namespace magfilt
