// checkpoint.h: the whole future-relevant state of a run as bytes, and back. A run
// restored from a checkpoint continues bit-identically to one that never stopped: the
// checkpoint holds positions, velocities, forces, spins and moments, the integrator's
// history (ABM3/Beeman), the neighbour lists as built (entries, spatial order, build
// positions, build counts, tangential springs), the held far dipole part and the step of
// its last evaluation, the flow and cake state, and the run loop's own progress (sample
// sequence, next sample time, the result's sample columns). Scratch that every stage
// writes before it reads is not saved.
//
// format (little-endian): header "MAGFCKPT", format version, model fingerprint, step,
// t, sample seq, payload length; the payload; a 64-bit checksum of all that precedes it.
// restore_checkpoint rejects another format version, another model (fingerprint) and a
// damaged checkpoint (length, checksum, sizes, indices) with CheckpointError.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/model/model.h"
#include "core/step/state.h"

namespace magfilt {

// 2: the run loop's snapshot progress (RunProgress::snapshot_seq, next_snapshot,
// snapshot_step) follows the sample columns.
constexpr uint32_t kCheckpointVersion = 3;

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// what the run loop (run.cc) keeps beside the State.
struct RunProgress {
  int64_t seq = 0;         // samples taken so far (seq of the last one)
  double next_sample = 0;  // simulated time of the next sample [s]
  double wall_s = 0;       // wall-clock time of the run so far, over all attempts [s]
  // the result's sample columns (ResultBuilder): t [s], filtrate volume [m^3], dp [Pa]
  std::vector<double> sample_t, sample_v, sample_p;
  // particle snapshots taken so far (seq of the last one), the simulated time of the next
  // periodic one [s] and the step of the last one (-1: none yet).
  int64_t snapshot_seq = 0;
  double next_snapshot = 0;
  int64_t snapshot_step = -1;
};

// the header of a checkpoint, readable without the model.
struct CheckpointInfo {
  uint32_t version = 0;
  uint64_t fingerprint = 0;
  int64_t step = 0;
  double t = 0;  // [s]
  int64_t seq = 0;
  size_t bytes = 0;
};

// hash of everything in the model that shapes the run (geometry, particles, initial
// state, laws, numerics, intervals, stop rules); not the thread count, which does not
// change the result.
uint64_t model_fingerprint(const Model& m);

std::string save_checkpoint(const Model& m, const State& s, const RunProgress& run = {});

// s: a state of this model from make_state(m), not initialized. Throws CheckpointError.
void restore_checkpoint(const Model& m, std::string_view bytes, State& s,
                        RunProgress* run = nullptr);

// header only (checks magic and length, not the checksum). Throws CheckpointError.
CheckpointInfo peek_checkpoint(std::string_view bytes);

// 64-bit hash of bytes (the checkpoint's checksum; also used by tests on state dumps).
uint64_t hash_bytes(std::string_view bytes, uint64_t seed = 0);

}  // namespace magfilt
