// result.h: collects what the result needs while a run goes (samples for the Ruth fit)
// and fills the Result message at the end: filtrate, cake, Ruth line vs Kozeny-Carman,
// tortuosity, structure parameter, active terms, throughput.
#pragma once

#include <string>
#include <vector>

#include "core/model/model.h"
#include "core/step/state.h"
#include "magfilt/v1/job.pb.h"

namespace magfilt {

class ResultBuilder {
 public:
  explicit ResultBuilder(const Model& m) : m_(m) {}
  void add_sample(const v1::Sample& s);
  v1::Result finish(const State& s, const std::string& stop_reason, double wall_time_s);

 private:
  const Model& m_;
  // sample columns the fits need: time, filtrate volume, pressure drop
  std::vector<double> t_, v_, p_;
};

}  // namespace magfilt
