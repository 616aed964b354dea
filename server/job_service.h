// job_service.h: the magfilt.v1.JobService on the gRPC callback API. The callback threads
// only authenticate, check request fields and post the rest (compile, limits, SQLite) to
// executors; simulations run on the JobExecutor (the local worker pool or Slurm).
#pragma once

#include <grpcpp/grpcpp.h>

#include <atomic>

#include "magfilt/v1/service.grpc.pb.h"
#include "server/auth.h"
#include "server/executor.h"
#include "server/job_executor.h"
#include "server/job_hub.h"
#include "server/job_runner.h"
#include "server/job_store.h"
#include "server/page_token.h"

#include "core/model/estimate.h"

namespace magfilt {

// what one daemon admits; a bound <= 0 is no bound. Checked at submission, named in the
// error (INVALID_ARGUMENT for a job over a per-job limit, RESOURCE_EXHAUSTED for a full
// queue).
struct ServiceLimits {
  // QUEUED jobs of all users, and of one user.
  int64_t max_queued = 1000;
  int64_t max_queued_per_user = 200;
  // per job: particles of the compiled scene.
  int64_t max_particles = 1000000;
  // per job: estimated peak memory (core/model/estimate.h) [bytes].
  double max_job_memory_bytes = 8.0 * 1024 * 1024 * 1024;
  // per job: numerics.threads; 0 means the machine's cores.
  int max_threads = 0;
  // per job: particles x steps (core/model/estimate.h).
  double max_particle_steps = 1e13;
  // per job: stored bytes of its particle snapshots (output.snapshot_interval_s, the final
  // state included; core/snapshot.h) [bytes].
  double max_snapshot_bytes = 4.0 * 1024 * 1024 * 1024;
};

struct ServiceConfig {
  Authenticator auth;
  ServiceLimits limits;
  // compile + placement + insert of submissions; store reads and the other writes. Null:
  // run on the callback thread (only for a service used without a daemon).
  Executor* submit = nullptr;
  Executor* store = nullptr;
  // the local executor's workers and cores (0: the machine's): ExplainScene says the
  // threads a job would get from them (job_threads.h)
  int workers = 1;
  int cores = 0;
};

class JobServiceImpl final : public v1::JobService::CallbackService {
 public:
  JobServiceImpl(JobStore& store, JobHub& hub, JobExecutor& runner, ServiceConfig cfg = {});

  // new calls get UNAVAILABLE ("shutting down; reconnect") from now on.
  void stop_accepting() { stopping_ = true; }

  grpc::ServerUnaryReactor* CreateJob(grpc::CallbackServerContext* ctx,
                                      const v1::CreateJobRequest* req, v1::Job* resp) override;
  grpc::ServerUnaryReactor* GetJob(grpc::CallbackServerContext* ctx, const v1::GetJobRequest* req,
                                   v1::Job* resp) override;
  grpc::ServerUnaryReactor* ListJobs(grpc::CallbackServerContext* ctx,
                                     const v1::ListJobsRequest* req,
                                     v1::ListJobsResponse* resp) override;
  grpc::ServerUnaryReactor* CancelJob(grpc::CallbackServerContext* ctx,
                                      const v1::CancelJobRequest* req, v1::Job* resp) override;
  grpc::ServerUnaryReactor* DeleteJob(grpc::CallbackServerContext* ctx,
                                      const v1::DeleteJobRequest* req,
                                      v1::DeleteJobResponse* resp) override;
  grpc::ServerWriteReactor<v1::WatchJobEvent>* WatchJob(grpc::CallbackServerContext* ctx,
                                                        const v1::WatchJobRequest* req) override;
  grpc::ServerUnaryReactor* ListSamples(grpc::CallbackServerContext* ctx,
                                        const v1::ListSamplesRequest* req,
                                        v1::ListSamplesResponse* resp) override;
  grpc::ServerUnaryReactor* ListParticles(grpc::CallbackServerContext* ctx,
                                          const v1::ListParticlesRequest* req,
                                          v1::ListParticlesResponse* resp) override;

  grpc::ServerUnaryReactor* CreateStudy(grpc::CallbackServerContext* ctx,
                                        const v1::CreateStudyRequest* req,
                                        v1::Study* resp) override;
  grpc::ServerUnaryReactor* GetStudy(grpc::CallbackServerContext* ctx,
                                     const v1::GetStudyRequest* req, v1::Study* resp) override;
  grpc::ServerUnaryReactor* ImportJob(grpc::CallbackServerContext* ctx,
                                      const v1::ImportJobRequest* req, v1::Job* resp) override;
  grpc::ServerUnaryReactor* ValidateScene(grpc::CallbackServerContext* ctx,
                                          const v1::ValidateSceneRequest* req,
                                          v1::ValidateSceneResponse* resp) override;
  grpc::ServerUnaryReactor* ExplainScene(grpc::CallbackServerContext* ctx,
                                         const v1::ExplainSceneRequest* req,
                                         v1::ExplainSceneResponse* resp) override;
  // snapshot_reactor.cc
  grpc::ServerWriteReactor<v1::Snapshot>* ListSnapshots(
      grpc::CallbackServerContext* ctx, const v1::ListSnapshotsRequest* req) override;

  // jobs of one study at most.
  static constexpr int kMaxStudyJobs = 1000;

  // particles in one ListParticles page at most (76 encoded bytes each at worst, so a
  // page stays under gRPC's default 4 MiB receive limit).
  static constexpr int kMaxParticlesPerPage = 50000;

 private:
  // on the callback thread: the request's own fields, cheap limits.
  grpc::Status check_create(const v1::CreateJobRequest& req);
  // on the submit executor: compile, limits on the compiled model, insert, enqueue.
  grpc::Status create(const Caller& who, const v1::CreateJobRequest& req, v1::Job* resp);
  // authenticates, then runs body(caller) on `exec` (inline when null) and finishes.
  template <typename F>
  grpc::ServerUnaryReactor* unary(grpc::CallbackServerContext* ctx, const char* what,
                                  Executor* exec, F body);
  // compile and the per-job limits on the compiled model (shared by jobs and studies).
  grpc::Status admit(const v1::Scene& scene, std::shared_ptr<const Model>* model,
                     ModelEstimate* est);
  // a new job row as CreateJob makes it (id, names, hash, times, owner, executor).
  v1::Job new_job(const Caller& who, const v1::Scene& scene, const std::string& display_name,
                  const std::string& scene_json);
  // job_service_studies.cc
  grpc::Status create_study(const Caller& who, const v1::CreateStudyRequest& req, v1::Study* resp);
  grpc::Status import_job(const Caller& who, const v1::ImportJobRequest& req, v1::Job* resp);
  // job_service_explain.cc
  grpc::Status validate_scene(const v1::ValidateSceneRequest& req, v1::ValidateSceneResponse* resp);
  grpc::Status explain(const v1::ExplainSceneRequest& req, v1::ExplainSceneResponse* resp);
  grpc::Status get(const v1::GetJobRequest& req, v1::Job* resp);
  grpc::Status list(const v1::ListJobsRequest& req, v1::ListJobsResponse* resp);
  grpc::Status cancel(const Caller& who, const v1::CancelJobRequest& req, v1::Job* resp);
  grpc::Status remove(const Caller& who, const v1::DeleteJobRequest& req);
  grpc::Status samples(const v1::ListSamplesRequest& req, v1::ListSamplesResponse* resp);
  grpc::Status particles(const v1::ListParticlesRequest& req, v1::ListParticlesResponse* resp);
  // the stored job with the live latest sample of a running one.
  std::optional<v1::Job> load(const std::string& id, bool with_scene);

  JobStore& store_;
  // signs and checks the List calls' page tokens with the database's key.
  PageTokens tokens_;
  JobHub& hub_;
  JobExecutor& runner_;
  ServiceConfig cfg_;
  std::atomic<bool> stopping_{false};
};

// a fresh random 16-hex-digit id (jobs and studies).
std::string new_job_id();

// "jobs/0123456789abcdef" or "0123456789abcdef" -> the id ("" when empty).
std::string job_id_from(const std::string& name);

}  // namespace magfilt
