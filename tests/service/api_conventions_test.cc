// api_conventions_test.cc: resource names, the ListJobs filter grammar, opaque page
// tokens, idempotent CreateJob (request_id) and google.rpc.BadRequest details, in the
// store and through an in-process daemon.
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "client/cli_api.h"
#include "io/proto_json.h"
#include "server/list_filter.h"
#include "server/page_token.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

std::string parse_error(const std::string& filter) {
  JobFilter f;
  return parse_job_filter(filter, JobStore::kFilterFirstParam, &f);
}

TEST(FilterGrammar, AcceptsConditionsJoinedByAnd) {
  JobFilter f;
  EXPECT_EQ(parse_job_filter(R"(state=running AND labels.magnetic.b_t="0.1" AND id!="3f*")",
                             JobStore::kFilterFirstParam, &f),
            "");
  EXPECT_EQ(f.conditions, 3);
  // state, label key and value, the id pattern.
  ASSERT_EQ(f.params.size(), 4u);
  EXPECT_TRUE(f.params[0].is_int);
  EXPECT_EQ(f.params[0].i, int64_t(v1::RUNNING));
  EXPECT_EQ(f.params[1].s, "magnetic.b_t");
  EXPECT_EQ(f.params[2].s, "0.1");
  EXPECT_EQ(f.params[3].s, "3f*");
  EXPECT_NE(f.sql.find("NOT"), std::string::npos);
  JobFilter empty;
  EXPECT_EQ(parse_job_filter("", JobStore::kFilterFirstParam, &empty), "");
  EXPECT_EQ(empty.conditions, 0);
}

TEST(FilterGrammar, BadFiltersNameThePositionAndWhatWasExpected) {
  EXPECT_EQ(parse_error("state"), "position 6: expected = or != after 'state'");
  EXPECT_EQ(parse_error("state=SUCCEEDED OR state=FAILED"),
            "position 17: OR is not supported (conditions are joined by AND only)");
  EXPECT_EQ(parse_error("state=SUCCEEDED state=FAILED"),
            "position 17: expected AND between conditions (got 'state')");
  EXPECT_EQ(parse_error("display_name=\"open"),
            "position 14: unterminated string (a \" opened here is never closed)");
  EXPECT_EQ(parse_error("state=DONE").substr(0, 19), "position 7: state: ");
  EXPECT_NE(parse_error("colour=red").find("position 1: unknown field 'colour'"),
            std::string::npos);
  EXPECT_NE(parse_error("label=x").find("labels.KEY"), std::string::npos);
  EXPECT_EQ(parse_error("(state=RUNNING)").substr(0, 11), "position 1:");
  EXPECT_EQ(parse_error("state=RUNNING AND"), "position 18: expected a condition after AND");
  EXPECT_EQ(parse_error("state>RUNNING").substr(0, 11), "position 6:");
  EXPECT_EQ(parse_error("name=3f2a").substr(0, 11), "position 6:");
  std::string many;
  for (int i = 0; i < kMaxFilterConditions + 1; ++i)
    many += (i ? " AND " : "") + std::string("id=x");
  EXPECT_NE(parse_error(many).find("at most 20 conditions"), std::string::npos);
}

TEST(PageTokens, RoundTripAndRejectTamperingOtherListsAndOtherFilters) {
  PageTokens t(std::string(32, '\x5a'));
  const std::string tok = t.encode("jobs", 1234, "state=RUNNING");
  int64_t cursor = 0;
  ASSERT_TRUE(t.decode(tok, "jobs", "state=RUNNING", &cursor));
  EXPECT_EQ(cursor, 1234);
  // opaque: the cursor is not readable in the token.
  EXPECT_EQ(tok.find("1234"), std::string::npos);
  EXPECT_FALSE(t.decode(tok, "samples", "state=RUNNING", &cursor));
  EXPECT_FALSE(t.decode(tok, "jobs", "state=FAILED", &cursor));
  EXPECT_FALSE(t.decode("1234", "jobs", "state=RUNNING", &cursor));
  EXPECT_FALSE(t.decode("", "jobs", "state=RUNNING", &cursor));
  // every single-character edit is caught.
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
  for (size_t i = 0; i < tok.size(); ++i) {
    std::string bad = tok;
    bad[i] = alphabet[(alphabet.find(bad[i]) + 1) % alphabet.size()];
    EXPECT_FALSE(t.decode(bad, "jobs", "state=RUNNING", &cursor)) << "edit at " << i;
  }
  // another database's key does not accept it.
  PageTokens other(std::string(32, '\x33'));
  EXPECT_FALSE(other.decode(tok, "jobs", "state=RUNNING", &cursor));
}

TEST(PageTokens, HmacMatchesRfc4231TestCase2) {
  const std::string mac = hmac_sha256("Jefe", "what do ya want for nothing?");
  std::string hex;
  for (unsigned char c : mac) {
    char b[3];
    std::snprintf(b, sizeof b, "%02x", c);
    hex += b;
  }
  EXPECT_EQ(hex, "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  std::string back;
  ASSERT_TRUE(base64url_decode(base64url_encode("any carnal pleas"), &back));
  EXPECT_EQ(back, "any carnal pleas");
  EXPECT_EQ(base64url_encode("\xfb\xff"), "-_8");
}

class ApiTest : public ::testing::Test {
 protected:
  void SetUp() override { d_ = std::make_unique<TestDaemon>(dir_.path() + "/api.db", 1); }

  // a QUEUED job with a chosen id and labels, straight into the store (never run).
  void put(const std::string& id, const std::string& name,
           std::map<std::string, std::string> labels = {}, const std::string& study = "") {
    v1::Job j = new_job(id);
    j.set_display_name(name);
    j.set_study_id(study);
    for (auto& [k, v] : labels) (*j.mutable_labels())[k] = v;
    d_->daemon().store().insert_job(j, "{}");
  }

  grpc::Status list(const std::string& filter, std::vector<std::string>* ids, int page_size = 2) {
    v1::ListJobsRequest req;
    req.set_filter(filter);
    req.set_page_size(page_size);
    while (true) {
      v1::ListJobsResponse resp;
      auto st = d_->stub().ListJobs(TestDaemon::ctx().get(), req, &resp);
      if (!st.ok()) return st;
      for (const auto& j : resp.jobs()) ids->push_back(j.id());
      if (resp.next_page_token().empty()) return st;
      req.set_page_token(resp.next_page_token());
    }
  }

  TempDir dir_;
  std::unique_ptr<TestDaemon> d_;
};

TEST_F(ApiTest, FilterSelectsByLabelStateNameAndIdPrefixAcrossPages) {
  put("aa00000000000001", "fig6 B=0", {{"magnetic.b_t", "0"}}, "5500000000000001");
  put("aa00000000000002", "fig6 B=0.1", {{"magnetic.b_t", "0.1"}}, "5500000000000001");
  put("aa00000000000003", "fig6 B=0.1 seed 2", {{"magnetic.b_t", "0.1"}, {"seed", "2"}},
      "5500000000000001");
  put("bb00000000000004", "other", {{"magnetic.b_t", "0.10"}});
  put("bb00000000000005", "fig6 lone");
  std::vector<std::string> ids;
  ASSERT_TRUE(list(R"(labels.magnetic.b_t="0.1")", &ids).ok());
  EXPECT_EQ(ids, (std::vector<std::string>{"aa00000000000003", "aa00000000000002"}));
  ids.clear();
  ASSERT_TRUE(list(R"(labels.magnetic.b_t!="0.1" AND state=queued)", &ids).ok());
  EXPECT_EQ(ids.size(), 3u);
  ids.clear();
  ASSERT_TRUE(list(R"(display_name="fig6*" AND study=5500000000000001)", &ids, 1).ok());
  EXPECT_EQ(ids.size(), 3u);  // three pages of one
  ids.clear();
  ASSERT_TRUE(list(R"(id="bb*")", &ids).ok());
  EXPECT_EQ(ids, (std::vector<std::string>{"bb00000000000005", "bb00000000000004"}));
  ids.clear();
  ASSERT_TRUE(list("name=jobs/aa00000000000002", &ids).ok());
  EXPECT_EQ(ids, (std::vector<std::string>{"aa00000000000002"}));
  ids.clear();
  ASSERT_TRUE(list("state=SUCCEEDED", &ids).ok());
  EXPECT_TRUE(ids.empty());
  // every job exactly once over pages of two
  ids.clear();
  ASSERT_TRUE(list("", &ids).ok());
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 5u);
  EXPECT_EQ(ids.size(), 5u);

  auto st = list("state=SUCCEEDED OR state=FAILED", &ids);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  auto v = cli::field_violations(st);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].first, "filter");
  EXPECT_EQ(v[0].second.substr(0, 12), "position 17:");
}

TEST_F(ApiTest, PageTokensAreOpaqueAndBoundToTheirFilter) {
  for (int i = 1; i <= 4; ++i) put("cc0000000000000" + std::to_string(i), "p");
  v1::ListJobsRequest req;
  req.set_page_size(1);
  req.set_filter("display_name=p");
  v1::ListJobsResponse first;
  ASSERT_TRUE(d_->stub().ListJobs(TestDaemon::ctx().get(), req, &first).ok());
  const std::string tok = first.next_page_token();
  ASSERT_FALSE(tok.empty());
  // not a row number any more
  EXPECT_NE(tok.find_first_not_of("0123456789"), std::string::npos);
  req.set_page_token(tok);
  v1::ListJobsResponse second;
  ASSERT_TRUE(d_->stub().ListJobs(TestDaemon::ctx().get(), req, &second).ok());
  ASSERT_EQ(second.jobs_size(), 1);
  EXPECT_NE(second.jobs(0).id(), first.jobs(0).id());

  std::string tampered = tok;
  tampered[tampered.size() / 2] = tampered[tampered.size() / 2] == 'A' ? 'B' : 'A';
  req.set_page_token(tampered);
  v1::ListJobsResponse r;
  auto st = d_->stub().ListJobs(TestDaemon::ctx().get(), req, &r);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(cli::field_violations(st).size(), 1u);
  EXPECT_EQ(cli::field_violations(st)[0].first, "page_token");
  // the same token with another filter
  req.set_page_token(tok);
  req.set_filter("display_name=q");
  st = d_->stub().ListJobs(TestDaemon::ctx().get(), req, &r);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // the old bare row numbers
  req.set_filter("display_name=p");
  req.set_page_token("3");
  st = d_->stub().ListJobs(TestDaemon::ctx().get(), req, &r);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(ApiTest, PageTokensSurviveADaemonRestartOnTheSameDatabase) {
  for (int i = 1; i <= 3; ++i) put("dd0000000000000" + std::to_string(i), "r");
  v1::ListJobsRequest req;
  req.set_page_size(1);
  v1::ListJobsResponse first;
  ASSERT_TRUE(d_->stub().ListJobs(TestDaemon::ctx().get(), req, &first).ok());
  d_->shutdown();
  d_.reset();
  d_ = std::make_unique<TestDaemon>(dir_.path() + "/api.db", 1);
  req.set_page_token(first.next_page_token());
  v1::ListJobsResponse second;
  auto st = d_->stub().ListJobs(TestDaemon::ctx().get(), req, &second);
  ASSERT_TRUE(st.ok()) << st.error_message();
  ASSERT_EQ(second.jobs_size(), 1);
  EXPECT_EQ(second.jobs(0).id(), "dd00000000000002");
}

v1::CreateJobRequest create_request(const std::string& request_id, double end_time_s = 0.002) {
  v1::CreateJobRequest req;
  *req.mutable_scene() = tiny_scene(5, end_time_s);
  req.set_display_name("idempotent");
  req.set_request_id(request_id);
  return req;
}

// three identical CreateJob calls with request_id at once; each answer's job id (and its
// state checked when `state` is given)
std::vector<std::string> create_at_once(TestDaemon& d, const std::string& request_id,
                                        std::optional<v1::JobState> state = std::nullopt) {
  std::vector<std::string> ids(3);
  std::vector<std::thread> threads;
  for (int i = 0; i < 3; ++i) {
    threads.emplace_back([&, i] {
      v1::Job job;
      auto st = d.stub().CreateJob(TestDaemon::ctx().get(), create_request(request_id), &job);
      EXPECT_TRUE(st.ok()) << st.error_message();
      if (state) EXPECT_EQ(job.state(), *state);
      ids[size_t(i)] = job.id();
    });
  }
  for (auto& t : threads) t.join();
  return ids;
}

TEST_F(ApiTest, ThreeIdenticalCreateJobsWithOneRequestIdMakeOneJob) {
  // concurrent, as retries after a lost answer may be.
  const std::vector<std::string> ids = create_at_once(*d_, "run-42");
  EXPECT_FALSE(ids[0].empty());
  EXPECT_EQ(ids[0], ids[1]);
  EXPECT_EQ(ids[1], ids[2]);
  std::vector<std::string> listed;
  ASSERT_TRUE(list("display_name=idempotent", &listed).ok());
  EXPECT_EQ(listed.size(), 1u);
  // and once more after it finished: still the same job, now with its state
  EXPECT_EQ(wait_for_state(*d_, ids[0], v1::SUCCEEDED).state(), v1::SUCCEEDED);
  v1::Job again;
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), create_request("run-42"), &again).ok());
  EXPECT_EQ(again.id(), ids[0]);
  EXPECT_EQ(again.state(), v1::SUCCEEDED);
  // without a request_id every call is a new job
  v1::Job a, b;
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), create_request(""), &a).ok());
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), create_request(""), &b).ok());
  EXPECT_NE(a.id(), b.id());
}

// a request served from the result cache keeps its request_id: its retries, one after
// the other and at once, are that copy, not a copy each
TEST_F(ApiTest, RetriesOfARequestServedFromTheCacheMakeOneJob) {
  v1::Job first;
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), create_request(""), &first).ok());
  EXPECT_EQ(wait_for_state(*d_, first.id(), v1::SUCCEEDED).state(), v1::SUCCEEDED);
  const std::vector<std::string> ids = create_at_once(*d_, "cached-7", v1::SUCCEEDED);
  v1::Job again;
  ASSERT_TRUE(
      d_->stub().CreateJob(TestDaemon::ctx().get(), create_request("cached-7"), &again).ok());
  EXPECT_NE(ids[0], first.id());  // a copy of the first job, under its own id
  EXPECT_EQ(ids[0], ids[1]);
  EXPECT_EQ(ids[1], ids[2]);
  EXPECT_EQ(again.id(), ids[0]);
  std::vector<std::string> listed;
  ASSERT_TRUE(list("display_name=idempotent", &listed).ok());
  EXPECT_EQ(listed.size(), 2u);  // the first job and the one copy
}

TEST_F(ApiTest, ARequestIdReusedForAnotherRequestIsAlreadyExists) {
  v1::Job job;
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), create_request("r-1"), &job).ok());
  auto st = d_->stub().CreateJob(TestDaemon::ctx().get(), create_request("r-1", 0.003), &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_NE(st.error_message().find("r-1"), std::string::npos);
  st = d_->stub().CreateJob(TestDaemon::ctx().get(), create_request("bad id!"), &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  ASSERT_EQ(cli::field_violations(st).size(), 1u);
  EXPECT_EQ(cli::field_violations(st)[0].first, "request_id");
  EXPECT_EQ(wait_for_state(*d_, job.id(), v1::SUCCEEDED).state(), v1::SUCCEEDED);
}

TEST_F(ApiTest, InvalidSceneFieldsComeBackAsBadRequestFieldViolations) {
  v1::CreateJobRequest req = create_request("");
  req.mutable_scene()->mutable_particles()->set_count(-3);
  req.mutable_scene()->mutable_particles()->set_diameter_m(-1);
  v1::Job job;
  auto st = d_->stub().CreateJob(TestDaemon::ctx().get(), req, &job);
  ASSERT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  auto v = cli::field_violations(st);
  std::set<std::string> fields;
  for (auto& [f, why] : v) {
    fields.insert(f);
    EXPECT_NE(why.find("must be"), std::string::npos) << f << ": " << why;
  }
  EXPECT_EQ(fields, (std::set<std::string>{"scene.particles.count", "scene.particles.diameter_m"}));
  // the message stays one readable line for clients that ignore the details
  EXPECT_NE(st.error_message().find("particles.count: "), std::string::npos);
  // a request-level field
  v1::ListJobsRequest lr;
  lr.set_page_size(5000);
  v1::ListJobsResponse lresp;
  st = d_->stub().ListJobs(TestDaemon::ctx().get(), lr, &lresp);
  ASSERT_EQ(cli::field_violations(st).size(), 1u);
  EXPECT_EQ(cli::field_violations(st)[0].first, "page_size");
}

TEST_F(ApiTest, JobsAreNamedJobsSlashIdAndTheOldIdFieldKeepsWorking) {
  put("ee00000000000001", "named");
  v1::GetJobRequest req;
  req.set_name("jobs/ee00000000000001");
  v1::Job job;
  ASSERT_TRUE(d_->stub().GetJob(TestDaemon::ctx().get(), req, &job).ok());
  EXPECT_EQ(job.name(), "jobs/ee00000000000001");
  v1::GetJobRequest old;
  old.set_id("ee00000000000001");
  ASSERT_TRUE(d_->stub().GetJob(TestDaemon::ctx().get(), old, &job).ok());
  old.set_id("jobs/ee00000000000001");
  ASSERT_TRUE(d_->stub().GetJob(TestDaemon::ctx().get(), old, &job).ok());
  // name must be the resource name
  req.set_name("ee00000000000001");
  auto st = d_->stub().GetJob(TestDaemon::ctx().get(), req, &job);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(cli::field_violations(st).at(0).first, "name");
  // the other calls take the name too
  v1::CreateJobRequest cr;
  *cr.mutable_scene() = long_scene();
  v1::Job running;
  ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), cr, &running).ok());
  v1::CancelJobRequest c;
  c.set_name(running.name());
  ASSERT_TRUE(d_->stub().CancelJob(TestDaemon::ctx().get(), c, &job).ok());
  EXPECT_EQ(wait_for_state(*d_, running.id(), v1::CANCELLED).state(), v1::CANCELLED);
  v1::DeleteJobRequest del;
  del.set_name(running.name());
  v1::DeleteJobResponse dr;
  ASSERT_TRUE(d_->stub().DeleteJob(TestDaemon::ctx().get(), del, &dr).ok());
  req.set_name(running.name());
  EXPECT_EQ(d_->stub().GetJob(TestDaemon::ctx().get(), req, &job).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

class CliIdsTest : public ApiTest {
 protected:
  void SetUp() override {
    ApiTest::SetUp();
    ctx_.server = d_->addr();
    put("3f2a000000000001", "one");
    put("3f2a000000000002", "two");
    put("3f2b000000000003", "three");
  }
  cli::Context ctx_;
};

TEST_F(CliIdsTest, AUniquePrefixResolvesAndAnAmbiguousOneListsTheCandidates) {
  std::string id;
  EXPECT_EQ(cli::resolve_job_id(ctx_, "show", "3f2b", &id), cli::kExitOk);
  EXPECT_EQ(id, "3f2b000000000003");
  EXPECT_EQ(cli::resolve_job_id(ctx_, "show", "jobs/3f2a000000000002", &id), cli::kExitOk);
  EXPECT_EQ(id, "3f2a000000000002");
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::resolve_job_id(ctx_, "show", "3f2a", &id), cli::kExitBadInput);
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("ambiguous"), std::string::npos) << err;
  EXPECT_NE(err.find("3f2a000000000001 (one)"), std::string::npos) << err;
  EXPECT_NE(err.find("3f2a000000000002 (two)"), std::string::npos) << err;
  testing::internal::CaptureStderr();
  EXPECT_EQ(cli::resolve_job_id(ctx_, "show", "77", &id), cli::kExitNotFound);
  err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("no job id starts with 77"), std::string::npos) << err;
}

TEST_F(CliIdsTest, CancelTakesSeveralIdsAndGoesOnPastOneThatFails) {
  // three long jobs on one worker: one RUNNING, two QUEUED.
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    v1::CreateJobRequest cr;
    *cr.mutable_scene() = long_scene();
    v1::Job j;
    ASSERT_TRUE(d_->stub().CreateJob(TestDaemon::ctx().get(), cr, &j).ok());
    ids.push_back(j.id());
  }
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  // the first and (by a 12-digit prefix) the last, with an unknown id between them.
  int rc = cli::for_each_job(ctx_, "cancel", {ids[0], "0000000000000000", ids[2].substr(0, 12)},
                             [&](const std::string& id) { return cli::cancel(ctx_, id); });
  std::string out = testing::internal::GetCapturedStdout();
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(rc, cli::kExitNotFound) << err;
  EXPECT_NE(err.find("job 0000000000000000 not found"), std::string::npos) << err;
  EXPECT_EQ(wait_for_state(*d_, ids[0], v1::CANCELLED).state(), v1::CANCELLED);
  EXPECT_EQ(wait_for_state(*d_, ids[2], v1::CANCELLED).state(), v1::CANCELLED);
  EXPECT_NE(d_->daemon().store().get_job(ids[1])->state(), v1::CANCELLED);
  v1::CancelJobRequest c;
  c.set_name("jobs/" + ids[1]);
  v1::Job j;
  ASSERT_TRUE(d_->stub().CancelJob(TestDaemon::ctx().get(), c, &j).ok());
  EXPECT_EQ(wait_for_state(*d_, ids[1], v1::CANCELLED).state(), v1::CANCELLED);
}

TEST_F(CliIdsTest, SubmitDashReadsTheSceneFromStandardInput) {
  std::istringstream in(io::to_json(tiny_scene(7, 0.002), true));
  auto* old = std::cin.rdbuf(in.rdbuf());
  testing::internal::CaptureStdout();
  cli::SubmitArgs args{"-", {"particles.seed=9"}, "piped", false};
  int rc = cli::submit(ctx_, args);
  std::string out = testing::internal::GetCapturedStdout();
  std::cin.rdbuf(old);
  ASSERT_EQ(rc, cli::kExitOk);
  auto job = d_->daemon().store().get_job(out.substr(0, 16));
  ASSERT_TRUE(job.has_value()) << out;
  EXPECT_EQ(job->scene().particles().count(), 7);
  EXPECT_EQ(job->scene().particles().seed(), 9u);
  EXPECT_EQ(job->display_name(), "piped");
  // nothing on standard input is a clear error, not an empty scene
  std::istringstream empty("  \n");
  old = std::cin.rdbuf(empty.rdbuf());
  testing::internal::CaptureStderr();
  rc = cli::submit(ctx_, args);
  std::string err = testing::internal::GetCapturedStderr();
  std::cin.rdbuf(old);
  EXPECT_EQ(rc, cli::kExitBadInput);
  EXPECT_NE(err.find("standard input: empty"), std::string::npos) << err;
}

}  // namespace
}  // namespace magfilt
