// hostile_requests_test.cc: the gRPC rows of docs/operations.md "Hostile input", one test
// each: bad CreateJob scenes and request fields, and page tokens never issued. Each gets
// its status code and a message naming the field.
#include <gtest/gtest.h>

#include <fstream>

#include "client/cli.h"
#include "core/model/compile.h"
#include "io/proto_json.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

class HostileRequest : public ::testing::Test {
 protected:
  grpc::Status create(const v1::Scene& scene, const std::string& display_name = "") {
    v1::CreateJobRequest req;
    *req.mutable_scene() = scene;
    req.set_display_name(display_name);
    v1::Job job;
    return d_.stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  }
  TempDir dir_;
  TestDaemon d_{dir_.path() + "/h.db", 1};
};

void expect_status(const grpc::Status& st, grpc::StatusCode code,
                   const std::vector<std::string>& fragments) {
  EXPECT_EQ(st.error_code(), code) << st.error_message();
  for (const auto& f : fragments)
    EXPECT_NE(st.error_message().find(f), std::string::npos)
        << "'" << f << "' not in: " << st.error_message();
}

constexpr auto kInvalid = grpc::StatusCode::INVALID_ARGUMENT;

TEST_F(HostileRequest, CreateJobWithoutScene) {
  v1::CreateJobRequest req;
  v1::Job job;
  expect_status(d_.stub().CreateJob(TestDaemon::ctx().get(), req, &job), kInvalid,
                {"scene: required"});
}

TEST_F(HostileRequest, NanDiameter) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_diameter_m(std::nan(""));
  expect_status(create(s), kInvalid, {"particles.diameter_m: must be in (1e-08, 0.01] (got nan)"});
}

TEST_F(HostileRequest, InfiniteEndTime) {
  v1::Scene s = tiny_scene();
  s.mutable_stop()->set_end_time_s(INFINITY);
  expect_status(create(s), kInvalid, {"stop.end_time_s: must be in (0, 1000] (got inf)"});
}

TEST_F(HostileRequest, NegativeBoxLength) {
  v1::Scene s = tiny_scene();
  s.mutable_domain()->set_ly_m(-1e-4);
  expect_status(create(s), kInvalid, {"domain.ly_m: must be > 0 (got -0.0001)"});
}

TEST_F(HostileRequest, ZeroDensity) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_density_kg_m3(0);
  expect_status(create(s), kInvalid, {"particles.density_kg_m3: must be > 0 (got 0)"});
}

// found by the fuzzer: in range, but the mass underflows (was accepted, NaN intervals).
TEST_F(HostileRequest, SubnormalDensity) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_density_kg_m3(7.40152184666597e-310);
  expect_status(create(s), kInvalid,
                {"particles.density_kg_m3: gives a particle of mass 0 kg at diameter 1e-05 m, "
                 "too small to integrate (got 7.4e-310)"});
}

TEST_F(HostileRequest, HugeCount) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(2000000000);
  expect_status(create(s), kInvalid, {"particles.count: must be in [0, 1e+06] (got 2e+09)"});
}

TEST_F(HostileRequest, HugeSolidsFractionCount) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  s.mutable_particles()->set_solids_volume_fraction(0.5);
  s.mutable_domain()->set_lx_m(0.1);
  s.mutable_domain()->set_ly_m(0.1);
  s.mutable_domain()->set_liquid_height_m(1);
  expect_status(
      create(s), kInvalid,
      {"particles.solids_volume_fraction: gives about 9.5493e+12 particles", "at most 1e+06"});
}

// found by review: the daemon drew and placed every particle before its --max-particles
// check; it now refuses from the scene alone (a million spheres are never placed).
TEST_F(HostileRequest, SolidsFractionOverDaemonParticleLimit) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  s.mutable_particles()->set_solids_volume_fraction(0.3);
  // 0.3 x 4e-3 x 4e-3 x 1e-4 m^3 in spheres of 5.24e-16 m^3: 9.2e5, under the validation
  // bound of 1e6
  s.mutable_domain()->set_lx_m(4e-3);
  s.mutable_domain()->set_ly_m(4e-3);
  s.mutable_domain()->set_liquid_height_m(1e-4);
  ASSERT_TRUE(check_scene_fields(s).empty()) << join_field_errors(check_scene_fields(s));
  ServiceLimits lim;
  lim.max_particles = 1000;
  DaemonOptions o;
  o.listen = {"127.0.0.1:0"};
  o.db_path = dir_.path() + "/lim.db";
  o.limits = lim;
  Daemon limited(o);
  auto stub = v1::JobService::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(limited.port()), grpc::InsecureChannelCredentials()));
  v1::CreateJobRequest req;
  *req.mutable_scene() = s;
  v1::Job job;
  expect_status(stub->CreateJob(TestDaemon::ctx().get(), req, &job), kInvalid,
                {"particles.solids_volume_fraction: about 916732 particles exceeds this "
                 "daemon's limit of 1000 per job (magfiltd --max-particles)"});
}

TEST_F(HostileRequest, OverlappingExplicitParticles) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  for (int i = 0; i < 3; ++i) {
    auto* e = s.mutable_particles()->add_explicit_();
    e->set_x_m(5e-5);
    e->set_y_m(5e-5);
    e->set_z_m(1e-4 + i * 1.5e-5);
  }
  s.mutable_particles()->mutable_explicit_(2)->set_z_m(1.2e-4);
  expect_status(create(s), kInvalid,
                {"particles.explicit[2]: overlaps particles.explicit[1] by 0.5 of the smaller "
                 "diameter"});
}

TEST_F(HostileRequest, ExplicitParticleOutsideBox) {
  v1::Scene s = tiny_scene();
  s.mutable_particles()->set_count(0);
  auto* e = s.mutable_particles()->add_explicit_();
  e->set_x_m(1);
  e->set_y_m(5e-5);
  e->set_z_m(1e-4);
  expect_status(create(s), kInvalid, {"particles.explicit[0].x_m: must be in [0, 0.0001) (got 1)"});
}

TEST_F(HostileRequest, TimeStepNegative) {
  v1::Scene s = tiny_scene();
  s.mutable_numerics()->set_dt_s(-1e-6);
  expect_status(create(s), kInvalid, {"numerics.dt_s: must be in (0, 0.01] (got -1e-06)"});
}

TEST_F(HostileRequest, TimeStepTiny) {
  v1::Scene s = tiny_scene();
  s.mutable_numerics()->set_dt_s(1e-300);
  expect_status(create(s), kInvalid,
                {"numerics.dt_s: gives 2e+298 steps of 1e-300 s", "at most 1e+10"});
}

TEST_F(HostileRequest, MegabyteDisplayName) {
  expect_status(create(tiny_scene(), std::string(1 << 20, 'x')), kInvalid,
                {"display_name: at most 200 characters (got 1048576)"});
}

TEST_F(HostileRequest, MegabyteSceneName) {
  v1::Scene s = tiny_scene();
  s.set_name(std::string(1 << 20, 'x'));
  expect_status(create(s), kInvalid, {"name: must be at most 200 characters (got 1048576)"});
}

// 200 characters of two bytes each are 200 characters, not 400.
TEST_F(HostileRequest, DisplayNameLimitCountsCharacters) {
  std::string name;
  for (int i = 0; i < 200; ++i) name += "\xc3\xa9";  // e acute
  EXPECT_TRUE(create(tiny_scene(), name).ok());
  expect_status(create(tiny_scene(), name + "x"), kInvalid,
                {"display_name: at most 200 characters (got 201)"});
}

// gRPC's protobuf parser refuses the request before the service sees it, and gRPC C++
// answers a request it cannot parse with UNIMPLEMENTED and no message (grpc/grpc#30454);
// the daemon logs the field. The magfilt CLI refuses such a --name before sending it.
TEST_F(HostileRequest, InvalidUtf8DisplayName) {
  expect_status(create(tiny_scene(), "caf\xff"), grpc::StatusCode::UNIMPLEMENTED, {});
}

TEST_F(HostileRequest, InvalidUtf8SceneName) {
  v1::Scene s = tiny_scene();
  s.set_name("caf\xff");
  expect_status(create(s), grpc::StatusCode::UNIMPLEMENTED, {});
}

TEST_F(HostileRequest, InvalidUtf8NameFromTheCli) {
  const std::string path = dir_.path() + "/scene.json";
  std::ofstream(path) << io::to_json(tiny_scene(), true);
  cli::Context ctx;
  ctx.server = d_.addr();
  ctx.timeout_s = 10;
  testing::internal::CaptureStderr();
  const int rc = cli::submit(ctx, {path, {}, "caf\xff", false});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, cli::kExitBadInput);
  EXPECT_NE(err.find("magfilt: submit: --name is not valid UTF-8 (byte 0xff at offset 3)"),
            std::string::npos)
      << err;
}

TEST_F(HostileRequest, ThreadsAboveDaemonCores) {
  v1::Scene s = tiny_scene();
  s.mutable_numerics()->set_threads(256);
  expect_status(create(s), kInvalid, {"numerics.threads: at most", "got 256"});
}

TEST_F(HostileRequest, ListJobsPageTokenNeverIssued) {
  v1::ListJobsRequest req;
  req.set_page_token("not-a-token");
  v1::ListJobsResponse resp;
  expect_status(d_.stub().ListJobs(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"page_token: not a token from a previous ListJobs response"});
}

TEST_F(HostileRequest, ListJobsPageTokenNegative) {
  v1::ListJobsRequest req;
  req.set_page_token("-5");
  v1::ListJobsResponse resp;
  expect_status(d_.stub().ListJobs(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"page_token: not a token from a previous ListJobs response"});
}

TEST_F(HostileRequest, ListJobsPageTokenOverflow) {
  v1::ListJobsRequest req;
  req.set_page_token("99999999999999999999999");
  v1::ListJobsResponse resp;
  expect_status(d_.stub().ListJobs(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"page_token: not a token from a previous ListJobs response"});
}

TEST_F(HostileRequest, ListJobsPageSizeTooLarge) {
  v1::ListJobsRequest req;
  req.set_page_size(5000);
  v1::ListJobsResponse resp;
  expect_status(d_.stub().ListJobs(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"page_size: must be in [0, 1000] (got 5000)"});
}

TEST_F(HostileRequest, ListJobsUnknownState) {
  v1::ListJobsRequest req;
  req.set_state(static_cast<v1::JobState>(77));
  v1::ListJobsResponse resp;
  expect_status(d_.stub().ListJobs(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"state: unknown job state 77"});
}

// ListSamples pages by seq (no token): a negative one is refused, one past the end is empty.
TEST_F(HostileRequest, ListSamplesNegativeFromSeq) {
  v1::Job job;
  v1::CreateJobRequest c;
  *c.mutable_scene() = tiny_scene();
  ASSERT_TRUE(d_.stub().CreateJob(TestDaemon::ctx().get(), c, &job).ok());
  v1::ListSamplesRequest req;
  req.set_id(job.id());
  req.set_from_seq(-1);
  v1::ListSamplesResponse resp;
  expect_status(d_.stub().ListSamples(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"from_seq: must be >= 0 (got -1)"});
  req.set_from_seq(int64_t(1) << 62);
  EXPECT_TRUE(d_.stub().ListSamples(TestDaemon::ctx().get(), req, &resp).ok());
  EXPECT_EQ(resp.samples_size(), 0);
}

TEST_F(HostileRequest, ListSamplesUnknownJob) {
  v1::ListSamplesRequest req;
  req.set_id("jobs/0000000000000000");
  v1::ListSamplesResponse resp;
  expect_status(d_.stub().ListSamples(TestDaemon::ctx().get(), req, &resp),
                grpc::StatusCode::NOT_FOUND, {"job 0000000000000000 not found"});
}

TEST_F(HostileRequest, ListParticlesPageTokenNeverIssued) {
  v1::ListParticlesRequest req;
  req.set_id("0000000000000000");
  req.set_page_token("zz");
  v1::ListParticlesResponse resp;
  expect_status(d_.stub().ListParticles(TestDaemon::ctx().get(), req, &resp), kInvalid,
                {"page_token: not a token from a previous ListParticles response"});
}

// found by review: NOT_FOUND echoed the whole megabyte id back.
TEST_F(HostileRequest, GetJobMegabyteId) {
  v1::GetJobRequest req;
  req.set_id(std::string(1 << 20, 'a'));
  v1::Job job;
  const grpc::Status st = d_.stub().GetJob(TestDaemon::ctx().get(), req, &job);
  expect_status(st, kInvalid, {"id: at most 64 characters (got 1048576)"});
  EXPECT_LT(st.error_message().size(), 200u);
}

}  // namespace
}  // namespace magfilt
