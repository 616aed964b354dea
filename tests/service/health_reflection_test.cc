// health_reflection_test.cc: the standard gRPC health service and server reflection answer
// (raw calls through the generic stub, so no extra generated code is needed).
#include <grpcpp/generic/generic_stub.h>

#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "test_daemon.h"

namespace magfilt {
namespace {

grpc::ByteBuffer bytes(const std::string& s) {
  grpc::Slice slice(s);
  return grpc::ByteBuffer(&slice, 1);
}

std::string str(const grpc::ByteBuffer& b) {
  std::vector<grpc::Slice> slices;
  EXPECT_TRUE(b.Dump(&slices).ok());
  std::string out;
  for (auto& s : slices) out.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return out;
}

TEST(HealthAndReflection, HealthCheckSaysServing) {
  TempDir dir;
  TestDaemon d(dir.path() + "/h.db");
  grpc::GenericStub stub(grpc::CreateChannel(d.addr(), grpc::InsecureChannelCredentials()));
  auto ctx = TestDaemon::ctx();
  // HealthCheckRequest{service: ""} is the empty message.
  grpc::ByteBuffer req = bytes(""), resp;
  std::promise<grpc::Status> done;
  stub.UnaryCall(ctx.get(), "/grpc.health.v1.Health/Check", grpc::StubOptions(), &req, &resp,
                 [&](grpc::Status st) { done.set_value(st); });
  grpc::Status st = done.get_future().get();
  ASSERT_TRUE(st.ok()) << st.error_message();
  // HealthCheckResponse{status: SERVING (1)}: field 1, varint 1.
  EXPECT_EQ(str(resp), std::string("\x08\x01", 2));
}

// HealthCheckResponse.status of Check(service) [1 SERVING, 2 NOT_SERVING; -1: call failed]
int health_status(const std::string& addr, const std::string& service) {
  grpc::GenericStub stub(grpc::CreateChannel(addr, grpc::InsecureChannelCredentials()));
  auto ctx = TestDaemon::ctx();
  // HealthCheckRequest{service}: field 1, length-delimited
  grpc::ByteBuffer req = bytes(std::string("\x0a", 1) + char(service.size()) + service), resp;
  std::promise<grpc::Status> done;
  stub.UnaryCall(ctx.get(), "/grpc.health.v1.Health/Check", grpc::StubOptions(), &req, &resp,
                 [&](grpc::Status st) { done.set_value(st); });
  if (!done.get_future().get().ok()) return -1;
  const std::string r = str(resp);
  return r.size() == 2 && r[0] == '\x08' ? r[1] : 0;
}

TEST(HealthAndReflection, JobServiceHealthByNameAndNotServingOnShutdown) {
  TempDir dir;
  // a run that holds its worker after the shutdown asked it to stop, until released:
  // the window in which the stopping daemon still answers health checks
  std::promise<void> running, release;
  auto released = release.get_future().share();
  RunFn hold = [&](const v1::Scene&, RunSink& sink) {
    running.set_value();
    while (!sink.cancel_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    released.wait();
    RunOutcome out;
    out.status = RunOutcome::Status::kCancelled;
    return out;
  };
  TestDaemon d(dir.path() + "/hn.db", 1, hold);
  EXPECT_EQ(health_status(d.addr(), "magfilt.v1.JobService"), 1);
  EXPECT_EQ(health_status(d.addr(), ""), 1);
  EXPECT_EQ(health_status(d.addr(), "no.such.Service"), -1);  // unknown names: NOT_FOUND

  v1::CreateJobRequest req;
  *req.mutable_scene() = tiny_scene();
  v1::Job job;
  ASSERT_TRUE(d.stub().CreateJob(TestDaemon::ctx().get(), req, &job).ok());
  ASSERT_EQ(running.get_future().wait_for(std::chrono::seconds(30)), std::future_status::ready);
  std::thread stopper([&] { d.shutdown(); });
  // both names flip to NOT_SERVING (2) as the shutdown begins
  int whole = 0, named = 0;
  for (int k = 0; k < 3000 && (whole != 2 || named != 2); ++k) {
    whole = health_status(d.addr(), "");
    named = health_status(d.addr(), "magfilt.v1.JobService");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(whole, 2);
  EXPECT_EQ(named, 2);
  release.set_value();
  stopper.join();
}

TEST(HealthAndReflection, ReflectionListsTheJobService) {
  TempDir dir;
  TestDaemon d(dir.path() + "/r.db");
  grpc::GenericStub stub(grpc::CreateChannel(d.addr(), grpc::InsecureChannelCredentials()));
  grpc::CompletionQueue cq;
  auto ctx = TestDaemon::ctx();
  auto call = stub.PrepareCall(
      ctx.get(), "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", &cq);
  void* tag = nullptr;
  bool ok = false;
  auto step = [&](intptr_t want) {
    ASSERT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(reinterpret_cast<intptr_t>(tag), want);
    EXPECT_TRUE(ok);
  };
  call->StartCall(reinterpret_cast<void*>(1));
  step(1);
  // ServerReflectionRequest{list_services: ""}: field 7, length-delimited, empty.
  grpc::ByteBuffer req = bytes(std::string("\x3a\x00", 2)), resp;
  call->Write(req, reinterpret_cast<void*>(2));
  step(2);
  call->Read(&resp, reinterpret_cast<void*>(3));
  step(3);
  std::string body = str(resp);
  EXPECT_NE(body.find("magfilt.v1.JobService"), std::string::npos);
  EXPECT_NE(body.find("grpc.health.v1.Health"), std::string::npos);
  call->WritesDone(reinterpret_cast<void*>(4));
  step(4);
  grpc::Status st;
  call->Finish(&st, reinterpret_cast<void*>(5));
  step(5);
  EXPECT_TRUE(st.ok()) << st.error_message();
  cq.Shutdown();
  while (cq.Next(&tag, &ok)) {
  }
}

}  // namespace
}  // namespace magfilt
