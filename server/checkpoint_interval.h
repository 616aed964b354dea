// checkpoint_interval.h: when a running job's next periodic checkpoint is due. A
// checkpoint stops the job's steps while the core writes its whole state into bytes and
// the store takes them (about 6 us per particle on this machine: 226 B per particle,
// docs/performance/service.md "Checkpoints"), so a fixed interval would cost a large scene a
// growing share of its run (1e6 particles: ~6 s every 60 s). The interval is therefore the
// larger of the operator's --checkpoint-every and the last checkpoint's cost over
// kMaxShare: checkpoints take at most that share of the worker's time, and a crash loses at
// most one interval of progress.
#pragma once

#include <algorithm>

namespace magfilt {

struct CheckpointInterval {
  // the share of a job's wall time its periodic checkpoints may take
  static constexpr double kMaxShare = 0.005;

  double every_s = 0;  // --checkpoint-every [s]; 0: only at shutdown

  // the wall time from the end of a checkpoint that took cost_s [s] to the next [s]
  double after(double cost_s) const { return std::max(every_s, std::max(0.0, cost_s) / kMaxShare); }
};

}  // namespace magfilt
