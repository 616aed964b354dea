// subprocess.h: runs a command (no shell) and collects its exit code, stdout and stderr,
// within a time bound. Used by the Slurm executor for sbatch, squeue, scontrol, scancel.
#pragma once

#include <string>
#include <vector>

namespace magfilt {

struct CommandResult {
  // the exit code; -1 when the command could not be started (not on PATH) or was killed
  // at the time bound (then `error` says which).
  int exit_code = -1;
  std::string out, err;
  std::string error;
  bool ok() const { return exit_code == 0; }
  // one line for logs and job errors: stderr's last non-empty line, else `error`, else
  // "exit code N".
  std::string reason() const;
};

// argv[0] is looked up on PATH. The child gets no stdin; it is killed (SIGKILL) after
// timeout_s.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_s = 30);

}  // namespace magfilt
