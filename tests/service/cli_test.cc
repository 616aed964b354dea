// cli_test.cc: the CLI commands' exit codes against an in-process daemon.
#include <fstream>

#include <gtest/gtest.h>

#include "client/cli.h"
#include "io/csv.h"
#include "io/proto_json.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

TEST(CliExitCodes, MapStatusCodes) {
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::OK), 0);
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::INVALID_ARGUMENT), 2);
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::NOT_FOUND), 3);
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::FAILED_PRECONDITION), 1);
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::UNAVAILABLE), 5);
  EXPECT_EQ(cli::exit_code_for(grpc::StatusCode::DEADLINE_EXCEEDED), 5);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<TestDaemon>(dir_.path() + "/cli.db");
    ctx_.server = daemon_->addr();
    ctx_.timeout_s = 10;
    scene_path_ = dir_.path() + "/scene.json";
    std::ofstream(scene_path_) << io::to_json(tiny_scene(20, 0.005), true);
  }
  TempDir dir_;
  std::unique_ptr<TestDaemon> daemon_;
  cli::Context ctx_;
  std::string scene_path_;
};

TEST_F(CliTest, SubmitPrintsTheIdAloneAndWatchExitsZero) {
  testing::internal::CaptureStdout();
  cli::SubmitArgs args{scene_path_, {"particles.seed=3"}, "cli", false};
  int rc = cli::submit(ctx_, args);
  std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  ASSERT_EQ(out.size(), 17u) << out;  // 16 hex digits and a newline
  std::string id = out.substr(0, 16);
  EXPECT_EQ(out.find_first_not_of("0123456789abcdef"), 16u);
  auto job = daemon_->daemon().store().get_job(id);
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->scene().particles().seed(), 3u);
  EXPECT_EQ(job->display_name(), "cli");

  std::ostringstream lines;
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::watch(ctx_, id, lines), 0);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("SUCCEEDED"), std::string::npos) << err;
  EXPECT_NE(lines.str().find("V/A="), std::string::npos);

  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::samples(ctx_, id, true), 0);
  std::string csv = testing::internal::GetCapturedStdout();
  EXPECT_EQ(csv.rfind(io::samples_csv_header(), 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + daemon_->daemon().store().max_seq(id));

  // particles --csv: magfilt-sim's particles.csv bytes for the stored particles.
  std::string want = io::particles_csv_header();
  for (const auto& p : daemon_->daemon().store().particles(id)) {
    want += io::particles_csv_row(p);
  }
  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::particles(ctx_, id, true), 0);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), want);
  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::particles(ctx_, id, false), 0);
  std::string table = testing::internal::GetCapturedStdout();
  // a header of the Particle fields, then a row a particle.
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'),
            1 + int64_t(daemon_->daemon().store().particles(id).size()));
  EXPECT_EQ(table.rfind(cli::table_header(*v1::Particle::descriptor()) + "\n", 0), 0u) << table;
  EXPECT_NE(table.find("vz_m_per_s"), std::string::npos);

  // samples without --csv: the same columns as a table.
  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::samples(ctx_, id, false), 0);
  table = testing::internal::GetCapturedStdout();
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'),
            1 + daemon_->daemon().store().max_seq(id));
  EXPECT_EQ(table.rfind(cli::table_header(*v1::Sample::descriptor()) + "\n", 0), 0u) << table;
}

TEST_F(CliTest, BadInputIsTwoUnknownIsThreeOtherIsOne) {
  testing::internal::CaptureStderr();
  // a scene the daemon rejects (INVALID_ARGUMENT).
  EXPECT_EQ(cli::submit(ctx_, {scene_path_, {"particles.diameter_m=-1e-5"}, "", false}), 2);
  // a bad --set and a missing file never reach the daemon.
  EXPECT_EQ(cli::submit(ctx_, {scene_path_, {"particles.diameterm=1"}, "", false}), 2);
  EXPECT_EQ(cli::submit(ctx_, {scene_path_, {"nonsense"}, "", false}), 2);
  EXPECT_EQ(cli::submit(ctx_, {dir_.path() + "/missing.json", {}, "", false}), 2);
  EXPECT_EQ(cli::list(ctx_, "SLEEPING", false), 2);
  EXPECT_EQ(cli::show(ctx_, "0123456789abcdef", false), 3);
  EXPECT_EQ(cli::samples(ctx_, "0123456789abcdef", true), 3);
  EXPECT_EQ(cli::particles(ctx_, "0123456789abcdef", true), 3);
  EXPECT_EQ(cli::cancel(ctx_, "0123456789abcdef"), 3);
  EXPECT_EQ(cli::remove(ctx_, "0123456789abcdef"), 3);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("particles.diameter_m: must be"), std::string::npos) << err;
  EXPECT_NE(err.find("diameterm"), std::string::npos) << err;

  // nobody listening: exit 5 with one readable line.
  cli::Context dead = ctx_;
  daemon_->shutdown();
  dead.timeout_s = 2;
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::show(dead, "0123456789abcdef", false), 5);
  err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace magfilt
