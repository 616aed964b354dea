// job_threads.h: the threads a job of the local executor runs on, the daemon's share of
// the cores between its workers (docs/performance/service.md, "Threads").
#pragma once

#include <string_view>

#include "core/api.h"

namespace magfilt {

// RunOptions for a job that starts while `running` jobs (itself included) run on a
// daemon of `workers` workers, on `cores` cores (0: std::thread::hardware_concurrency()).
//
// A job whose thread choice adapts (numerics.threads_fixed off) gets the share of the
// jobs running when it starts: alone it gets numerics.threads up to every core, as in
// magfilt-sim. Its steps use those threads only while each has a core free (the run
// counts the machine's runnable threads, the other jobs' included: core/step/
// thread_choice.h), so a job that starts later makes it step on one thread instead of
// oversubscribing the cores.
//
// A job with numerics.threads_fixed uses its threads at every step whatever runs beside,
// so it gets the static share cores / workers: jobs x threads never exceeds the cores.
RunOptions job_run_options(bool threads_fixed, int workers, int running, int cores,
                           std::string_view resume = {});

}  // namespace magfilt
