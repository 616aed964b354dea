// compile.h: scene (editable spec, the protobuf message) -> immutable model, and the
// initial state. only this file and validate.cc read the scene.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "core/api.h"
#include "core/model/model.h"
#include "core/step/state.h"
#include "magfilt/v1/scene.pb.h"

namespace magfilt {

class ThreadPool;

// thrown by compile() for a scene that cannot be compiled (validation or placement).
struct CompileError : std::runtime_error {
  FieldError field;
  explicit CompileError(FieldError f) : std::runtime_error(f.to_string()), field(std::move(f)) {}
};

// the range and cross-field checks alone (validate_scene() = these + compile()); callers
// that compile anyway use this to compile once.
std::vector<FieldError> check_scene_fields(const v1::Scene& scene);

// the fraction of the stable dt an integrator runs at when numerics.dt_safety is 0: the
// largest whose error stays at the chaos floor of the settling bed and within the
// quickstart's tolerance, a factor 4 below the first failed run
// (docs/performance/speed-accuracy.md "Recommendation: dt_safety", docs/physics.md §5.3).
double default_dt_safety(IntegratorKind kind);

// the threads numerics.threads asks for (0 meaning 1): the model's Model::threads
int scene_threads(const v1::Scene& scene);

// throws CompileError for the physics checks (unstable dt, placement). a pool, if given,
// runs the random placement's tries (the same model).
Model compile(const v1::Scene& scene, ThreadPool* pool = nullptr);

// the field checks, then compile: the model, or the errors (all field errors, else the
// one compile reported). validate_scene, explain_scene and run_scene all start here.
struct Checked {
  std::optional<Model> model;
  std::vector<FieldError> errors;
};
Checked check_and_compile(const v1::Scene& scene, ThreadPool* pool = nullptr);

// check_and_compile() with the random placement on the threads a run of the scene gets
// (job_threads() of numerics.threads): the model a run starts from (run_scene compiles
// this way; a caller that reports the field errors itself compiles with it once, then
// runs the model with run_compiled())
Checked compile_for_run(const v1::Scene& scene, const RunOptions& opts = {});

// run_scene() on a model compiled earlier from the same scene, as it is (the daemon
// compiles at submission to check its limits and hands the model to the worker).
RunOutcome run_compiled(const v1::Scene& scene, const Model& m, RunSink& sink,
                        const RunOptions& opts = {});

// sizes every array the run needs (a step allocates nothing afterwards), sets the
// initial positions and velocities, builds the neighbour lists, evaluates F(t=0).
State make_state(const Model& m);

}  // namespace magfilt
