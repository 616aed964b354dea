// job_threads.cc: the local executor's share of the cores for one job.
#include "server/job_threads.h"

#include <algorithm>

namespace magfilt {

RunOptions job_run_options(bool threads_fixed, int workers, int running, int cores,
                           std::string_view resume) {
  RunOptions o;
  o.jobs = threads_fixed ? std::max(1, workers) : std::clamp(running, 1, std::max(1, workers));
  o.cores = std::max(0, cores);
  o.resume = resume;
  return o;
}

}  // namespace magfilt
