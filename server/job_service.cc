// job_service.cc: request validation and the unary handlers.
#include "server/job_service.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "core/utf8.h"
#include "io/proto_json.h"
#include "io/sha256.h"
#include "server/bad_request.h"
#include "server/job_progress.h"
#include "server/job_request.h"
#include "server/list_filter.h"
#include "server/watch_reactor.h"
#include "version/version.h"

namespace magfilt {
namespace {

using grpc::Status;
using grpc::StatusCode;

constexpr size_t kMaxDisplayName = 200;

}  // namespace

std::string new_job_id() {
  static std::mutex mu;
  static std::mt19937_64 rng{std::random_device{}()};
  std::lock_guard lk(mu);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

namespace {

Status permission_denied(const Caller& who, const std::string& id, const std::string& owner) {
  return Status(StatusCode::PERMISSION_DENIED,
                "job " + id + " belongs to " + (owner.empty() ? "nobody" : owner) +
                    "; only its owner or an admin may change it (you are " + who.user + ")");
}

constexpr size_t kMaxRequestId = 64;

Status check_request_id(const std::string& rid) {
  if (rid.size() > kMaxRequestId) {
    return invalid_field("request_id", "at most 64 characters (got " + std::to_string(rid.size()) +
                                           "); a UUID4 is 36");
  }
  for (size_t i = 0; i < rid.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(rid[i]);
    if (!(std::isalnum(c) || c == '.' || c == '_' || c == '~' || c == '-')) {
      return invalid_field("request_id", "only letters, digits and . _ ~ - (character " +
                                             std::to_string(i + 1) + " is not)");
    }
  }
  return Status::OK;
}

// what makes two CreateJobs with one request_id the same request.
std::string request_digest(const std::string& scene_json, const std::string& display_name) {
  return io::sha256_hex(scene_json + '\n' + display_name);
}

}  // namespace

JobServiceImpl::JobServiceImpl(JobStore& store, JobHub& hub, JobExecutor& runner, ServiceConfig cfg)
    : store_(store),
      tokens_(store.page_token_key()),
      hub_(hub),
      runner_(runner),
      cfg_(std::move(cfg)) {
  if (cfg_.limits.max_threads <= 0) {
    cfg_.limits.max_threads = std::max(1, int(std::thread::hardware_concurrency()));
  }
}

template <typename F>
grpc::ServerUnaryReactor* JobServiceImpl::unary(grpc::CallbackServerContext* ctx, const char* what,
                                                Executor* exec, F body) {
  auto* reactor = ctx->DefaultReactor();
  Caller who;
  Status st = cfg_.auth.authenticate(*ctx, &who);
  if (!st.ok()) {
    // the presented token is never logged.
    spdlog::warn("{} from {}: {}", what, who.peer, st.error_message());
    reactor->Finish(st);
    return reactor;
  }
  if (stopping_) {
    reactor->Finish(Status(StatusCode::UNAVAILABLE, "magfiltd is shutting down; reconnect"));
    return reactor;
  }
  // ctx, the request and the response stay valid until Finish.
  auto task = [ctx, reactor, what, who = std::move(who), body = std::move(body)]() mutable {
    Status st;
    if (ctx->IsCancelled()) {
      st = Status(StatusCode::CANCELLED, "the call was cancelled");
    } else if (ctx->deadline() < std::chrono::system_clock::now()) {
      st = Status(StatusCode::DEADLINE_EXCEEDED, "the deadline passed before the call ran");
    } else {
      try {
        st = body(who);
      } catch (const std::exception& e) {
        spdlog::error("{} by {}: {}", what, who.who(), e.what());
        st = Status(StatusCode::INTERNAL, std::string(what) + ": " + e.what());
      }
    }
    if (st.error_code() == StatusCode::PERMISSION_DENIED) {
      spdlog::warn("{} by {}: {}", what, who.who(), st.error_message());
    }
    reactor->Finish(with_field_violations(st));
  };
  if (!exec) {
    task();
  } else if (!exec->post(std::move(task))) {
    reactor->Finish(Status(StatusCode::RESOURCE_EXHAUSTED,
                           std::string("magfiltd is busy: ") + std::to_string(exec->queued()) +
                               " calls wait for its " + exec->name() + " threads; retry shortly"));
  }
  return reactor;
}

std::string job_id_from(const std::string& name) {
  constexpr std::string_view prefix = "jobs/";
  if (name.rfind(prefix, 0) == 0) return name.substr(prefix.size());
  return name;
}

std::optional<v1::Job> JobServiceImpl::load(const std::string& id, bool with_scene) {
  auto job = store_.get_job(id, {.scene = with_scene, .result = true, .latest = true});
  if (job && job->state() == v1::RUNNING) {
    if (auto ch = hub_.find(id)) {
      if (auto s = ch->latest(); s && s->seq() > job->latest().seq()) *job->mutable_latest() = *s;
    }
  }
  if (job) {
    std::optional<v1::Scene> scene;
    if (!with_scene && (job->state() == v1::RUNNING || job->state() == v1::QUEUED)) {
      scene = store_.scene_of(id);
    }
    fill_progress(&*job, with_scene ? &job->scene() : scene ? &*scene : nullptr, now_us());
  }
  return job;
}

Status JobServiceImpl::check_create(const v1::CreateJobRequest& req) {
  // gRPC's parser refuses invalid UTF-8 in a string field already; this names the field
  // for a request that reaches the service another way (in-process callers).
  if (std::string why = utf8_problem(req.display_name()); !why.empty()) {
    return Status(StatusCode::INVALID_ARGUMENT, "display_name: " + why);
  }
  if (Status st = check_request_id(req.request_id()); !st.ok()) return st;
  if (utf8_length(req.display_name()) > kMaxDisplayName) {
    return Status(StatusCode::INVALID_ARGUMENT,
                  "display_name: at most 200 characters (got " +
                      std::to_string(utf8_length(req.display_name())) + ")");
  }
  if (!req.has_scene()) return Status(StatusCode::INVALID_ARGUMENT, "scene: required");
  auto errors = check_scene_fields(req.scene());
  if (!errors.empty()) return invalid_fields(errors, "scene");
  const ServiceLimits& lim = cfg_.limits;
  if (req.scene().numerics().threads() > lim.max_threads) {
    return Status(StatusCode::INVALID_ARGUMENT,
                  "numerics.threads: at most " + std::to_string(lim.max_threads) +
                      " on this daemon (its cores, or magfiltd --max-threads; got " +
                      std::to_string(req.scene().numerics().threads()) + ")");
  }
  return Status::OK;
}

Status JobServiceImpl::admit(const v1::Scene& scene, std::shared_ptr<const Model>* model,
                             ModelEstimate* est) {
  const ServiceLimits& lim = cfg_.limits;
  // the particle limit before placement: drawing and placing an absurd count is the cost
  // the limit is there to refuse (the exact count is checked again after compile).
  if (const double n = estimate_particle_count(scene);
      lim.max_particles > 0 && n > lim.max_particles) {
    const auto& p = scene.particles();
    const bool listed = p.explicit__size() > 0, counted = p.count() > 0;
    return Status(StatusCode::INVALID_ARGUMENT,
                  fmt::format("{}: {}{:.0f} particles exceeds this daemon's limit of {} per job "
                              "(magfiltd --max-particles)",
                              listed    ? "particles.explicit"
                              : counted ? "particles.count"
                                        : "particles.solids_volume_fraction",
                              listed || counted ? "" : "about ", n, lim.max_particles));
  }
  try {
    *model = std::make_shared<const Model>(compile(scene));
  } catch (const CompileError& e) {
    return invalid_fields({e.field}, "scene");
  }
  *est = estimate_model(**model);
  auto over = [](const std::string& field, const std::string& what, const std::string& limit) {
    return Status(StatusCode::INVALID_ARGUMENT,
                  field + ": " + what + " exceeds this daemon's limit of " + limit);
  };
  const int64_t n = (*model)->n;
  if (lim.max_particles > 0 && n > lim.max_particles) {
    return over("particles.count", std::to_string(n) + " particles",
                std::to_string(lim.max_particles) + " per job (magfiltd --max-particles)");
  }
  if (lim.max_job_memory_bytes > 0 && est->memory_bytes > lim.max_job_memory_bytes) {
    return over("particles.count",
                fmt::format("estimated memory {:.0f} MiB", est->memory_bytes / 1048576.0),
                fmt::format("{:.0f} MiB per job (magfiltd --max-job-memory-mib)",
                            lim.max_job_memory_bytes / 1048576.0));
  }
  if (lim.max_particle_steps > 0 && est->particle_steps > lim.max_particle_steps) {
    return over("stop.end_time_s",
                fmt::format("estimated work {:.3g} particle-steps ({} particles x {:.3g} steps)",
                            est->particle_steps, n, est->steps),
                fmt::format("{:.3g} particle-steps per job (magfiltd --max-particle-steps)",
                            lim.max_particle_steps));
  }
  if (lim.max_snapshot_bytes > 0 && est->snapshot_bytes > lim.max_snapshot_bytes) {
    const bool periodic = scene.output().snapshot_interval_s() > 0;
    return over(periodic ? "output.snapshot_interval_s" : "particles.count",
                fmt::format("{:.0f} particle snapshots of {} particles ({:.0f} MiB stored)",
                            est->snapshots, n, est->snapshot_bytes / 1048576.0),
                fmt::format("{:.0f} MiB of snapshots per job (magfiltd --max-snapshot-mib)",
                            lim.max_snapshot_bytes / 1048576.0));
  }
  return Status::OK;
}

v1::Job JobServiceImpl::new_job(const Caller& who, const v1::Scene& scene,
                                const std::string& display_name, const std::string& scene_json) {
  v1::Job job;
  job.set_id(new_job_id());
  job.set_name("jobs/" + job.id());
  job.set_display_name(display_name.empty() ? scene.name() : display_name);
  job.set_state(v1::QUEUED);
  job.set_scene_hash(io::sha256_hex(scene_json));
  *job.mutable_create_time() = google::protobuf::util::TimeUtil::MicrosecondsToTimestamp(now_us());
  job.set_code_version(build_version());
  job.set_owner(who.user);
  job.set_executor(runner_.name());
  return job;
}

Status JobServiceImpl::create(const Caller& who, const v1::CreateJobRequest& req, v1::Job* resp) {
  std::string scene_json = io::canonical_json(req.scene());
  const std::string& rid = req.request_id();
  const std::string digest = rid.empty() ? "" : request_digest(scene_json, req.display_name());
  // a retry of a request already served: its job, without compiling the scene again.
  auto same_request = [&](const std::string& id) {
    auto job = load(id, true);
    if (!job) return not_found(id);
    spdlog::info("job {}: CreateJob by {} repeated request_id {}", id, who.who(), rid);
    *resp = std::move(*job);
    return Status::OK;
  };
  auto conflict = [&](const std::string& id) {
    return Status(StatusCode::ALREADY_EXISTS,
                  "request_id " + rid + " was used for another request (job " + id +
                      ", a different scene or display_name); use a new request_id");
  };
  if (!rid.empty()) {
    if (auto seen = store_.find_request(who.user, rid)) {
      return seen->second == digest ? same_request(seen->first) : conflict(seen->first);
    }
  }
  v1::Job job = new_job(who, req.scene(), req.display_name(), scene_json);
  *job.mutable_scene() = req.scene();
  // the same scene (seed included) run by this build before: its result, not a new run
  if (!req.recompute()) {
    std::optional<std::pair<std::string, std::string>> seen;
    std::string from = store_.insert_cached(job, scene_json, rid, digest, &seen);
    if (seen) return seen->second == digest ? same_request(seen->first) : conflict(seen->first);
    if (!from.empty()) {
      spdlog::info("job {}: by {} ({}), a copy of job {} (same scene {} and code version)",
                   job.id(), who.who(), job.display_name(), from, job.scene_hash().substr(0, 12));
      auto stored = load(job.id(), true);
      if (!stored) return not_found(job.id());
      *resp = std::move(*stored);
      return Status::OK;
    }
  }
  // compiled once here (placement included); the worker runs this model.
  std::shared_ptr<const Model> model;
  ModelEstimate est;
  if (Status st = admit(req.scene(), &model, &est); !st.ok()) return st;
  set_progress_reference(*model, &job);
  fill_progress(&job, &job.scene(), now_us());
  const ServiceLimits& lim = cfg_.limits;
  // committed before the reply: an accepted job survives a crash right after.
  std::string full;
  if (rid.empty()) {
    full = store_.insert_job_bounded(job, scene_json, lim.max_queued, lim.max_queued_per_user);
  } else {
    // checked again in the insert's transaction: of concurrent retries one inserts.
    std::string existing;
    switch (store_.insert_job_once(job, scene_json, lim.max_queued, lim.max_queued_per_user, rid,
                                   digest, &existing, &full)) {
      case JobStore::CreateOutcome::kExisting:
        return same_request(existing);
      case JobStore::CreateOutcome::kConflict:
        return conflict(existing);
      case JobStore::CreateOutcome::kFull:
      case JobStore::CreateOutcome::kInserted:
        break;
    }
  }
  if (!full.empty()) {
    spdlog::warn("CreateJob by {}: {}", who.who(), full);
    return Status(StatusCode::RESOURCE_EXHAUSTED, full);
  }
  spdlog::info("job {}: queued by {} ({}, scene {})", job.id(), who.who(), job.display_name(),
               job.scene_hash().substr(0, 12));
  runner_.enqueue(job.id(), std::move(model), est.memory_bytes);
  *resp = std::move(job);
  return Status::OK;
}

Status JobServiceImpl::get(const v1::GetJobRequest& req, v1::Job* resp) {
  std::string id;
  if (Status st = job_id_of(req, &id); !st.ok()) return st;
  auto job = load(id, true);
  if (!job) return not_found(id);
  *resp = std::move(*job);
  return Status::OK;
}

Status JobServiceImpl::list(const v1::ListJobsRequest& req, v1::ListJobsResponse* resp) {
  if (req.page_size() < 0 || req.page_size() > 1000) {
    return invalid_field("page_size",
                         "must be in [0, 1000] (got " + std::to_string(req.page_size()) + ")");
  }
  if (!v1::JobState_IsValid(req.state())) {
    return invalid_field("state", "unknown job state " + std::to_string(req.state()));
  }
  JobFilter filter;
  if (req.state() != v1::JOB_STATE_UNSPECIFIED) {
    add_state_condition(req.state(), JobStore::kFilterFirstParam, &filter);
  }
  if (!req.study_id().empty()) {
    std::string sid = req.study_id();
    if (sid.rfind("studies/", 0) == 0) sid = sid.substr(8);
    add_study_condition(sid, JobStore::kFilterFirstParam, &filter);
  }
  if (std::string why = parse_job_filter(req.filter(), JobStore::kFilterFirstParam, &filter);
      !why.empty()) {
    return invalid_field("filter", why);
  }
  // a token pages through the list it came from: same filter, state and study.
  const std::string binding =
      req.filter() + '\n' + std::to_string(req.state()) + '\n' + req.study_id();
  int64_t before = 0;
  if (!req.page_token().empty() && !tokens_.decode(req.page_token(), "jobs", binding, &before)) {
    return invalid_field("page_token",
                         "not a token from a previous ListJobs response with the same filter");
  }
  auto page =
      store_.list_jobs_filtered(req.page_size() == 0 ? 50 : req.page_size(), before, filter);
  const int64_t now = now_us();
  for (auto& j : page.jobs) {
    // a running job's newest sample may be in memory only; its progress needs the stop
    if (j.state() == v1::RUNNING || j.state() == v1::QUEUED) {
      if (auto ch = hub_.find(j.id())) {
        if (auto s = ch->latest(); s && s->seq() > j.latest().seq()) *j.mutable_latest() = *s;
      }
      auto scene = store_.scene_of(j.id());
      fill_progress(&j, scene ? &*scene : nullptr, now);
    } else {
      fill_progress(&j, nullptr, now);
    }
    *resp->add_jobs() = std::move(j);
  }
  if (page.next_key) resp->set_next_page_token(tokens_.encode("jobs", page.next_key, binding));
  return Status::OK;
}

Status JobServiceImpl::cancel(const Caller& who, const v1::CancelJobRequest& req, v1::Job* resp) {
  std::string id;
  if (Status st = job_id_of(req, &id); !st.ok()) return st;
  auto job = store_.get_job(id, {.scene = false, .result = false, .latest = false});
  if (!job) return not_found(id);
  if (!who.may_modify(job->owner())) return permission_denied(who, id, job->owner());
  if (job->state() == v1::SUCCEEDED || job->state() == v1::FAILED) {
    return Status(StatusCode::FAILED_PRECONDITION,
                  "job " + id + " is already " + v1::JobState_Name(job->state()));
  }
  spdlog::info("job {}: cancel by {}", id, who.who());
  runner_.cancel(id);
  auto now = load(id, true);
  if (!now) return not_found(id);
  *resp = std::move(*now);
  return Status::OK;
}

Status JobServiceImpl::remove(const Caller& who, const v1::DeleteJobRequest& req) {
  std::string id;
  if (Status st = job_id_of(req, &id); !st.ok()) return st;
  // the owner check and the delete are two statements: a job's owner never changes, so
  // a concurrent delete only turns this into NOT_FOUND.
  auto job = store_.get_job(id, {.scene = false, .result = false, .latest = false});
  if (!job) return not_found(id);
  if (!who.may_modify(job->owner())) return permission_denied(who, id, job->owner());
  v1::JobState state{};
  switch (store_.delete_job(id, &state)) {
    case JobStore::DeleteOutcome::kNotFound:
      return not_found(id);
    case JobStore::DeleteOutcome::kNotFinal:
      return Status(StatusCode::FAILED_PRECONDITION,
                    "job " + id + " is " + v1::JobState_Name(state) + "; cancel it first");
    case JobStore::DeleteOutcome::kDeleted:
      break;
  }
  spdlog::info("job {}: deleted by {}", id, who.who());
  return Status::OK;
}

grpc::ServerUnaryReactor* JobServiceImpl::CreateJob(grpc::CallbackServerContext* ctx,
                                                    const v1::CreateJobRequest* req,
                                                    v1::Job* resp) {
  if (Status st = check_create(*req); !st.ok()) {
    auto* reactor = ctx->DefaultReactor();
    reactor->Finish(with_field_violations(st));
    return reactor;
  }
  return unary(ctx, "CreateJob", cfg_.submit,
               [this, req, resp](const Caller& who) { return create(who, *req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::CreateStudy(grpc::CallbackServerContext* ctx,
                                                      const v1::CreateStudyRequest* req,
                                                      v1::Study* resp) {
  return unary(ctx, "CreateStudy", cfg_.submit,
               [this, req, resp](const Caller& who) { return create_study(who, *req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::GetStudy(grpc::CallbackServerContext* ctx,
                                                   const v1::GetStudyRequest* req,
                                                   v1::Study* resp) {
  return unary(ctx, "GetStudy", cfg_.store, [this, req, resp](const Caller&) {
    std::string id = req->name().empty() ? req->id() : req->name();
    if (!req->name().empty() && id.rfind("studies/", 0) != 0) {
      return invalid_field(
          "name", "a study's resource name is studies/{id} (got '" + id.substr(0, 80) + "')");
    }
    if (id.rfind("studies/", 0) == 0) id = id.substr(8);
    if (id.empty()) return invalid_field("name", "required (studies/{id})");
    auto s = store_.get_study(id);
    if (!s) return Status(StatusCode::NOT_FOUND, "study " + id + " not found");
    *resp = std::move(*s);
    return Status::OK;
  });
}

grpc::ServerUnaryReactor* JobServiceImpl::ImportJob(grpc::CallbackServerContext* ctx,
                                                    const v1::ImportJobRequest* req,
                                                    v1::Job* resp) {
  return unary(ctx, "ImportJob", cfg_.submit,
               [this, req, resp](const Caller& who) { return import_job(who, *req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::ValidateScene(grpc::CallbackServerContext* ctx,
                                                        const v1::ValidateSceneRequest* req,
                                                        v1::ValidateSceneResponse* resp) {
  return unary(ctx, "ValidateScene", cfg_.submit,
               [this, req, resp](const Caller&) { return validate_scene(*req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::ExplainScene(grpc::CallbackServerContext* ctx,
                                                       const v1::ExplainSceneRequest* req,
                                                       v1::ExplainSceneResponse* resp) {
  return unary(ctx, "ExplainScene", cfg_.submit,
               [this, req, resp](const Caller&) { return explain(*req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::GetJob(grpc::CallbackServerContext* ctx,
                                                 const v1::GetJobRequest* req, v1::Job* resp) {
  return unary(ctx, "GetJob", cfg_.store,
               [this, req, resp](const Caller&) { return get(*req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::ListJobs(grpc::CallbackServerContext* ctx,
                                                   const v1::ListJobsRequest* req,
                                                   v1::ListJobsResponse* resp) {
  return unary(ctx, "ListJobs", cfg_.store,
               [this, req, resp](const Caller&) { return list(*req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::CancelJob(grpc::CallbackServerContext* ctx,
                                                    const v1::CancelJobRequest* req,
                                                    v1::Job* resp) {
  return unary(ctx, "CancelJob", cfg_.store,
               [this, req, resp](const Caller& who) { return cancel(who, *req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::DeleteJob(grpc::CallbackServerContext* ctx,
                                                    const v1::DeleteJobRequest* req,
                                                    v1::DeleteJobResponse*) {
  return unary(ctx, "DeleteJob", cfg_.store,
               [this, req](const Caller& who) { return remove(who, *req); });
}

grpc::ServerUnaryReactor* JobServiceImpl::ListSamples(grpc::CallbackServerContext* ctx,
                                                      const v1::ListSamplesRequest* req,
                                                      v1::ListSamplesResponse* resp) {
  return unary(ctx, "ListSamples", cfg_.store,
               [this, req, resp](const Caller&) { return samples(*req, resp); });
}

grpc::ServerUnaryReactor* JobServiceImpl::ListParticles(grpc::CallbackServerContext* ctx,
                                                        const v1::ListParticlesRequest* req,
                                                        v1::ListParticlesResponse* resp) {
  return unary(ctx, "ListParticles", cfg_.store,
               [this, req, resp](const Caller&) { return particles(*req, resp); });
}

// a reactor that only reports an error.
class FailedWatch : public grpc::ServerWriteReactor<v1::WatchJobEvent> {
 public:
  explicit FailedWatch(const Status& st) { Finish(with_field_violations(st)); }
  void OnDone() override { delete this; }
};

grpc::ServerWriteReactor<v1::WatchJobEvent>* JobServiceImpl::WatchJob(
    grpc::CallbackServerContext* ctx, const v1::WatchJobRequest* req) {
  Caller who;
  if (Status st = cfg_.auth.authenticate(*ctx, &who); !st.ok()) {
    spdlog::warn("WatchJob from {}: {}", who.peer, st.error_message());
    return new FailedWatch(st);
  }
  if (stopping_) {
    return new FailedWatch(Status(StatusCode::UNAVAILABLE, "magfiltd is shutting down; reconnect"));
  }
  std::string id;
  if (Status st = job_id_of(*req, &id); !st.ok()) return new FailedWatch(st);
  if (req->from_seq() < 0) {
    return new FailedWatch(
        Status(StatusCode::INVALID_ARGUMENT,
               "from_seq: must be >= 0 (got " + std::to_string(req->from_seq()) + ")"));
  }
  spdlog::debug("job {}: watch by {}", id, who.who());
  // the job is read on the store executor, not here.
  return new WatchReactor(store_, hub_, cfg_.store, id, std::max<int64_t>(1, req->from_seq()));
}

}  // namespace magfilt
