// auth_test.cc: the tokens file, listen addresses and their credentials, and tokens and
// owners through a real in-process gRPC server (local credentials on loopback).
#include <sys/stat.h>

#include <fstream>

#include <grpcpp/security/credentials.h>
#include <gtest/gtest.h>

#include "server/auth.h"
#include "server/listen.h"
#include "test_daemon.h"

namespace magfilt {
namespace {

TEST(Tokens, ParsesUsersAndAdmins) {
  auto t = TokenTable::parse(
      "# comment\nalice  aaaaaaaaaaaaaaaa\n\nroot\trrrrrrrrrrrrrrrr admin  # the operator\n",
      "tokens");
  EXPECT_EQ(t.size(), 2u);
  auto a = t.find("aaaaaaaaaaaaaaaa");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->name, "alice");
  EXPECT_FALSE(a->admin);
  auto r = t.find("rrrrrrrrrrrrrrrr");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->admin);
  EXPECT_FALSE(t.find("aaaaaaaaaaaaaaab"));
  EXPECT_FALSE(t.find(""));
  EXPECT_FALSE(t.find("aaaaaaaaaaaaaaaaa"));
}

void expect_refused(const std::string& text, const std::string& why) {
  try {
    TokenTable::parse(text, "f");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const TokenFileError& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    // a token never appears in an error.
    EXPECT_EQ(std::string(e.what()).find("secret"), std::string::npos) << e.what();
  }
}

TEST(Tokens, RefusesBadLines) {
  expect_refused("", "no users");
  expect_refused("alice\n", "f:1: expected 'USER TOKEN'");
  expect_refused("alice secretsecretsecret root\n", "expected 'USER TOKEN'");
  expect_refused("alice secret\n", "shorter than 16");
  expect_refused("a secretsecretsecret1\na secretsecretsecret2\n", "f:2: user a appears twice");
  expect_refused("a secretsecretsecret1\nb secretsecretsecret1\n", "also another user's token");
}

TEST(Tokens, RefusesAFileOthersCanRead) {
  TempDir dir;
  std::string path = dir.path() + "/tokens";
  std::ofstream(path) << "alice aaaaaaaaaaaaaaaa\n";
  ::chmod(path.c_str(), 0644);
  EXPECT_THROW(TokenTable::load(path), TokenFileError);
  ::chmod(path.c_str(), 0640);
  EXPECT_EQ(TokenTable::load(path).size(), 1u);
  EXPECT_THROW(TokenTable::load(dir.path() + "/missing"), TokenFileError);
}

TEST(Listen, LoopbackAndUnix) {
  EXPECT_TRUE(parse_listen("127.0.0.1:50051").loopback);
  EXPECT_TRUE(parse_listen("127.3.4.5:0").loopback);
  EXPECT_TRUE(parse_listen("localhost:1").loopback);
  EXPECT_TRUE(parse_listen("[::1]:50051").loopback);
  EXPECT_EQ(parse_listen("[::1]:50051").host, "::1");
  EXPECT_FALSE(parse_listen("0.0.0.0:50051").loopback);
  EXPECT_FALSE(parse_listen("[::]:50051").loopback);
  EXPECT_FALSE(parse_listen("10.0.0.1:50051").loopback);
  EXPECT_FALSE(parse_listen("example.org:50051").loopback);
  auto u = parse_listen("unix:/run/magfilt/magfiltd.sock");
  EXPECT_TRUE(u.unix_socket);
  EXPECT_EQ(u.path, "/run/magfilt/magfiltd.sock");
  EXPECT_THROW(parse_listen("unix:"), ListenError);
  EXPECT_THROW(parse_listen("127.0.0.1"), ListenError);
  EXPECT_THROW(parse_listen("127.0.0.1:70000"), ListenError);
  EXPECT_THROW(parse_listen(":50051"), ListenError);
  EXPECT_THROW(parse_listen("::1:50051"), ListenError);
}

TEST(Listen, NonLoopbackNeedsTlsOrInsecure) {
  bool plaintext = true;
  TlsOptions none;
  EXPECT_TRUE(server_credentials(parse_listen("127.0.0.1:0"), none, false, &plaintext));
  EXPECT_FALSE(plaintext);
  try {
    server_credentials(parse_listen("0.0.0.0:0"), none, false, &plaintext);
    ADD_FAILURE() << "0.0.0.0 served without TLS";
  } catch (const ListenError& e) {
    EXPECT_NE(std::string(e.what()).find("--tls-cert and --tls-key, or say --insecure"),
              std::string::npos);
  }
  EXPECT_TRUE(server_credentials(parse_listen("0.0.0.0:0"), none, true, &plaintext));
  EXPECT_TRUE(plaintext);
  TlsOptions missing{"/nonexistent/cert.pem", "/nonexistent/key.pem", ""};
  EXPECT_THROW(server_credentials(parse_listen("0.0.0.0:0"), missing, false, &plaintext),
               ListenError);
}

TEST(Listen, DefaultIsLoopback) {
  DaemonOptions o;
  ASSERT_EQ(o.listen.size(), 1u);
  EXPECT_TRUE(parse_listen(o.listen[0]).loopback);
  EXPECT_TRUE(o.auth_tokens_file.empty());
}

// a stub whose calls carry `token` over local credentials ("" for none).
std::unique_ptr<v1::JobService::Stub> stub_with(const std::string& addr, const std::string& token) {
  auto creds = grpc::experimental::LocalCredentials(LOCAL_TCP);
  if (!token.empty()) {
    creds = grpc::CompositeChannelCredentials(creds, grpc::AccessTokenCredentials(token));
  }
  return v1::JobService::NewStub(grpc::CreateChannel(addr, creds));
}

TEST(Auth, TokensAndOwnersOverGrpc) {
  TempDir dir;
  std::string tokens = dir.path() + "/tokens";
  std::ofstream(tokens)
      << "alice aaaaaaaaaaaaaaaa\nbob bbbbbbbbbbbbbbbb\nroot rrrrrrrrrrrrrrrr admin\n";
  ::chmod(tokens.c_str(), 0600);
  DaemonOptions o;
  o.listen = {"127.0.0.1:0"};
  o.db_path = dir.path() + "/a.db";
  o.workers = 1;
  o.auth_tokens_file = tokens;
  Daemon d(o);
  std::string addr = "127.0.0.1:" + std::to_string(d.port());
  auto anon = stub_with(addr, "");
  auto wrong = stub_with(addr, "xxxxxxxxxxxxxxxx");
  auto alice = stub_with(addr, "aaaaaaaaaaaaaaaa");
  auto bob = stub_with(addr, "bbbbbbbbbbbbbbbb");
  auto root = stub_with(addr, "rrrrrrrrrrrrrrrr");

  v1::ListJobsRequest lr;
  v1::ListJobsResponse lresp;
  EXPECT_EQ(anon->ListJobs(TestDaemon::ctx().get(), lr, &lresp).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(wrong->ListJobs(TestDaemon::ctx().get(), lr, &lresp).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(alice->ListJobs(TestDaemon::ctx().get(), lr, &lresp).ok());

  v1::CreateJobRequest cr;
  *cr.mutable_scene() = long_scene();
  v1::Job job;
  ASSERT_TRUE(alice->CreateJob(TestDaemon::ctx().get(), cr, &job).ok());
  EXPECT_EQ(job.owner(), "alice");
  EXPECT_EQ(anon->CreateJob(TestDaemon::ctx().get(), cr, &job).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);

  // a watch needs a token too.
  {
    grpc::ClientContext c;
    v1::WatchJobRequest wr;
    wr.set_id(job.id());
    auto reader = anon->WatchJob(&c, wr);
    v1::WatchJobEvent ev;
    EXPECT_FALSE(reader->Read(&ev));
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }

  v1::CancelJobRequest cancel;
  cancel.set_id(job.id());
  v1::Job after;
  auto st = bob->CancelJob(TestDaemon::ctx().get(), cancel, &after);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::PERMISSION_DENIED) << st.error_message();
  EXPECT_NE(st.error_message().find("belongs to alice"), std::string::npos);
  ASSERT_TRUE(root->CancelJob(TestDaemon::ctx().get(), cancel, &after).ok());

  // wait for the cancel to land, then only the owner or an admin may delete.
  v1::GetJobRequest gr;
  gr.set_id(job.id());
  for (int i = 0; i < 200 && after.state() != v1::CANCELLED; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(bob->GetJob(TestDaemon::ctx().get(), gr, &after).ok());
  }
  ASSERT_EQ(after.state(), v1::CANCELLED);
  v1::DeleteJobRequest del;
  del.set_id(job.id());
  v1::DeleteJobResponse dresp;
  EXPECT_EQ(bob->DeleteJob(TestDaemon::ctx().get(), del, &dresp).error_code(),
            grpc::StatusCode::PERMISSION_DENIED);
  EXPECT_TRUE(alice->DeleteJob(TestDaemon::ctx().get(), del, &dresp).ok());
  EXPECT_EQ(alice->GetJob(TestDaemon::ctx().get(), gr, &after).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

}  // namespace
}  // namespace magfilt
