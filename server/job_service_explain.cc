// job_service_explain.cc: ValidateScene and ExplainScene (compile on the submit executor,
// nothing stored), the cost estimate calibrated on the rates recent jobs measured.
#include <algorithm>
#include <set>

#include <spdlog/spdlog.h>

#include "core/api.h"
#include "core/model/compile.h"
#include "core/model/estimate.h"
#include "core/model/expected_end.h"
#include "io/proto_json.h"
#include "io/sha256.h"
#include "server/job_service.h"
#include "server/job_threads.h"
#include "version/version.h"

namespace magfilt {
namespace {

using grpc::Status;
using grpc::StatusCode;

// recent results the calibration looks at, and how many with the same terms suffice.
constexpr int kCalibrationWindow = 50;
constexpr int kMinSameTerms = 1;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::set<std::string> term_names(const google::protobuf::RepeatedPtrField<v1::ActiveTerm>& terms) {
  std::set<std::string> out;
  for (const auto& t : terms) out.insert(t.name());
  return out;
}

void add_violations(const std::vector<FieldError>& errors, v1::ValidateSceneResponse* resp) {
  for (const auto& e : errors) {
    auto* v = resp->add_violations();
    v->set_field(e.path);
    v->set_description(e.message);
  }
}

}  // namespace

Status JobServiceImpl::validate_scene(const v1::ValidateSceneRequest& req,
                                      v1::ValidateSceneResponse* resp) {
  if (!req.has_scene()) return Status(StatusCode::INVALID_ARGUMENT, "scene: required");
  auto errors = check_scene_fields(req.scene());
  if (!errors.empty()) {
    add_violations(errors, resp);
    return Status::OK;
  }
  std::shared_ptr<const Model> model;
  ModelEstimate est;
  if (Status st = admit(req.scene(), &model, &est); !st.ok()) {
    // admit's message is "field: why"
    const std::string& msg = st.error_message();
    const auto colon = msg.find(": ");
    auto* v = resp->add_violations();
    v->set_field(colon == std::string::npos ? "scene" : msg.substr(0, colon));
    v->set_description(colon == std::string::npos ? msg : msg.substr(colon + 2));
    return Status::OK;
  }
  const ExpectedEnd end = expected_end(*model);
  resp->set_valid(true);
  resp->set_particles(model->n);
  resp->set_expected_end_t_s(end.t_s);
  resp->set_expected_basis(end.basis);
  resp->set_expected_steps(end.steps);
  resp->set_dt_s(model->dt);
  return Status::OK;
}

Status JobServiceImpl::explain(const v1::ExplainSceneRequest& req, v1::ExplainSceneResponse* resp) {
  if (!req.has_scene()) return Status(StatusCode::INVALID_ARGUMENT, "scene: required");
  auto errors = check_scene_fields(req.scene());
  if (!errors.empty()) return Status(StatusCode::INVALID_ARGUMENT, join_field_errors(errors));
  std::shared_ptr<const Model> model;
  ModelEstimate est;
  if (Status st = admit(req.scene(), &model, &est); !st.ok()) return st;
  const Model& m = *model;
  // the threads of a job that starts alone on this daemon (job_threads.h)
  const RunOptions opts = job_run_options(m.threads_fixed, cfg_.workers, 1, cfg_.cores);
  try {
    resp->set_text(explain_scene(req.scene(), opts));
  } catch (const std::invalid_argument& e) {
    return Status(StatusCode::INVALID_ARGUMENT, e.what());
  }
  const ExpectedEnd end = expected_end(m);
  resp->set_particles(m.n);
  resp->set_dt_s(m.dt);
  resp->set_expected_end_t_s(end.t_s);
  resp->set_expected_steps(end.steps);
  resp->set_expected_basis(end.basis);
  resp->set_end_time_s(m.end_time);
  resp->set_bound_steps(est.steps);
  resp->set_particle_steps(end.steps * m.n);
  resp->set_memory_bytes(est.memory_bytes);

  // the rate: the median throughput of recent jobs with the same force terms, else of
  // recent jobs, else the static per-entry cost model.
  std::set<std::string> names;
  for (const auto& t : m.terms) names.insert(t.name);
  std::vector<double> same, any;
  for (const auto& r : store_.recent_results(kCalibrationWindow)) {
    if (r.particle_steps_per_s() <= 0) continue;
    any.push_back(r.particle_steps_per_s());
    if (term_names(r.terms()) == names) same.push_back(r.particle_steps_per_s());
  }
  if (int(same.size()) >= kMinSameTerms) {
    resp->set_particle_steps_per_s(median(same));
    resp->set_calibration_jobs(int(same.size()));
    resp->set_rate_basis("measured: median of " + std::to_string(same.size()) +
                         " recent jobs with the same terms");
  } else if (!any.empty()) {
    resp->set_particle_steps_per_s(median(any));
    resp->set_calibration_jobs(int(any.size()));
    resp->set_rate_basis("measured: median of " + std::to_string(any.size()) +
                         " recent jobs (none with the same terms)");
  } else {
    const int threads = job_threads(m.threads, opts);
    const double ns = ns_per_particle_step(m, est.near_entries, est.far_entries);
    resp->set_particle_steps_per_s(threads * 1e9 / ns);
    resp->set_rate_basis(fmt::format(
        "model: {:.3g} ns per particle-step on {} thread(s) (no finished jobs to calibrate on)", ns,
        threads));
  }
  resp->set_estimated_wall_s(resp->particle_steps() / resp->particle_steps_per_s());
  resp->set_cached_job_id(
      store_.find_cached(io::sha256_hex(io::canonical_json(req.scene())), build_version()));
  return Status::OK;
}

}  // namespace magfilt
