// study_test.cc: studies (CreateStudy, GetStudy, ListJobs by study) and ImportJob on the
// local executor, in-process, with the real core; the CLI's sweep and import commands.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "client/cli.h"
#include "io/csv.h"
#include "io/proto_json.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

v1::Study create_study(TestDaemon& d, const v1::Scene& scene,
                       const std::vector<std::pair<std::string, std::vector<std::string>>>& params,
                       grpc::Status* st_out = nullptr) {
  v1::CreateStudyRequest req;
  *req.mutable_scene() = scene;
  req.set_display_name("sweep");
  for (const auto& [path, values] : params) {
    auto* p = req.add_parameters();
    p->set_path(path);
    for (const auto& v : values) p->add_values(v);
  }
  v1::Study s;
  auto st = d.stub().CreateStudy(TestDaemon::ctx().get(), req, &s);
  if (st_out) *st_out = st;
  return s;
}

TEST(StudyTest, CartesianProductAsJobsWithLabelsAndAStoredStudy) {
  TempDir tmp;
  TestDaemon d(tmp.path() + "/db.sqlite", 2);
  auto s = create_study(
      d, tiny_scene(20, 0.01),
      {{"particles.seed", {"1", "2"}}, {"process.pressure_pa", {"1e4", "2e4", "3e4"}}});
  ASSERT_EQ(s.job_ids_size(), 6);
  EXPECT_EQ(s.executor(), "local");
  for (const auto& id : s.job_ids()) {
    EXPECT_EQ(wait_for_state(d, id, v1::SUCCEEDED).state(), v1::SUCCEEDED);
  }
  // the last parameter varies fastest; labels and names carry the values.
  v1::GetJobRequest gr;
  gr.set_id(s.job_ids(4));
  v1::Job j;
  ASSERT_TRUE(d.stub().GetJob(TestDaemon::ctx().get(), gr, &j).ok());
  EXPECT_EQ(j.study_id(), s.id());
  EXPECT_EQ(j.labels().at("particles.seed"), "2");
  EXPECT_EQ(j.labels().at("process.pressure_pa"), "2e4");
  EXPECT_EQ(j.display_name(), "sweep particles.seed=2 process.pressure_pa=2e4");
  EXPECT_EQ(j.scene().particles().seed(), 2u);
  EXPECT_DOUBLE_EQ(j.scene().process().pressure_pa(), 2e4);
  EXPECT_EQ(j.executor(), "local");

  v1::GetStudyRequest sr;
  sr.set_id("studies/" + s.id());
  v1::Study back;
  ASSERT_TRUE(d.stub().GetStudy(TestDaemon::ctx().get(), sr, &back).ok());
  EXPECT_EQ(back.job_ids_size(), 6);
  EXPECT_EQ(back.job_ids(0), s.job_ids(0));
  ASSERT_EQ(back.parameters_size(), 2);
  EXPECT_EQ(back.parameters(1).values(2), "3e4");

  // another job, not in the study: list --study shows only the study's.
  v1::CreateJobRequest cr;
  *cr.mutable_scene() = tiny_scene();
  v1::Job other;
  ASSERT_TRUE(d.stub().CreateJob(TestDaemon::ctx().get(), cr, &other).ok());
  v1::ListJobsRequest lr;
  lr.set_study_id(s.id());
  v1::ListJobsResponse resp;
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), lr, &resp).ok());
  EXPECT_EQ(resp.jobs_size(), 6);
  for (const auto& job : resp.jobs()) EXPECT_EQ(job.study_id(), s.id());
}

TEST(StudyTest, ABadCombinationRefusesTheWholeStudyNamingIt) {
  TempDir tmp;
  TestDaemon d(tmp.path() + "/db.sqlite", 1);
  grpc::Status st;
  create_study(d, tiny_scene(), {{"particles.diameter_m", {"1e-5", "-1"}}}, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("combination 2 of 2 (particles.diameter_m=-1)"),
            std::string::npos)
      << st.error_message();
  create_study(d, tiny_scene(), {{"no.such_field", {"1"}}}, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  create_study(d, tiny_scene(), {}, &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::ListJobsResponse resp;
  ASSERT_TRUE(d.stub().ListJobs(TestDaemon::ctx().get(), {}, &resp).ok());
  EXPECT_EQ(resp.jobs_size(), 0);
}

TEST(StudyTest, CliSweepAndImportOfAMagfiltSimDirectory) {
  TempDir tmp;
  TestDaemon d(tmp.path() + "/db.sqlite", 1);
  cli::Context ctx;
  ctx.server = d.addr();
  std::string scene_path = tmp.path() + "/scene.json";
  std::ofstream(scene_path) << io::to_json(tiny_scene(20, 0.01), true);
  testing::internal::CaptureStdout();
  int rc = cli::sweep(ctx, {scene_path, {"particles.seed=3,4"}, "cli"});
  std::string out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  std::string sid = out.substr(0, out.find('\n'));
  EXPECT_EQ(sid.size(), 16u);
  EXPECT_EQ(cli::sweep(ctx, {scene_path, {"particles.seed"}, ""}), cli::kExitBadInput);

  // a directory as magfilt-sim writes it, with a half-written last sample row.
  std::string dir = tmp.path() + "/run";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/scene.json") << io::to_json(tiny_scene(), true);
  std::string samples = io::samples_csv_header();
  for (int i = 1; i <= 3; ++i) {
    v1::Sample s;
    s.set_seq(i);
    s.set_t_s(0.1 * i);
    samples += io::samples_csv_row(s);
  }
  std::ofstream(dir + "/samples.csv") << samples << "4,0.4,";
  v1::Result r;
  r.set_stop_reason("end_time");
  std::ofstream(dir + "/result.json") << io::to_json(r, true);
  v1::Particle p;
  p.set_diameter_m(1e-5);
  std::ofstream(dir + "/particles.csv") << io::particles_csv_header() << io::particles_csv_row(p);
  testing::internal::CaptureStdout();
  rc = cli::import_dirs(ctx, {dir}, "imported");
  out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  std::string id = out.substr(0, out.find('\n'));
  v1::GetJobRequest gr;
  gr.set_id(id);
  v1::Job j;
  ASSERT_TRUE(d.stub().GetJob(TestDaemon::ctx().get(), gr, &j).ok());
  EXPECT_EQ(j.state(), v1::SUCCEEDED);
  EXPECT_EQ(j.executor(), "import");
  EXPECT_EQ(j.latest().seq(), 3);
  EXPECT_EQ(j.result().stop_reason(), "end_time");
  EXPECT_NE(j.node().find(":" + dir), std::string::npos) << j.node();

  // a failed run: exit status and magfilt-sim's error line.
  std::ofstream(dir + "/exit_status") << "1\n";
  std::ofstream(dir + "/sim.err") << "magfilt-sim: FAILED: overlap too large\n";
  testing::internal::CaptureStdout();
  rc = cli::import_dirs(ctx, {dir}, "");
  out = testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, 0);
  gr.set_id(out.substr(0, out.find('\n')));
  ASSERT_TRUE(d.stub().GetJob(TestDaemon::ctx().get(), gr, &j).ok());
  EXPECT_EQ(j.state(), v1::FAILED);
  EXPECT_NE(j.error().find("magfilt-sim exit status 1: magfilt-sim: FAILED: overlap"),
            std::string::npos)
      << j.error();
  EXPECT_EQ(cli::import_dirs(ctx, {tmp.path() + "/missing"}, ""), cli::kExitBadInput);
}

}  // namespace
}  // namespace magfilt
