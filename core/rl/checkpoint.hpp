#pragma once
// Checkpoints: everything a run needs to continue bit for bit (networks, optimiser
// moments, replay buffer, curriculum, random generators, environment, step), in a
// versioned binary format (version 3):
//   "ROTORLAB-CHECKPOINT\n", u32 version, u64 n + n bytes of TrainingConfig JSON,
//   u64 k + k bytes of run identity (see core/run/run_folder.hpp),
//   u32 s sections, each u32 l + l bytes of name and u64 its size (Trainer::for_each_state's
//   sections: networks, optimisers, random streams, environment, acting, curriculum,
//   replay buffer with only the records written), the sections' bytes in that order,
//   u32 CRC-32 of all that precedes it.
// Versions 1 (no run identity) and 2 (u64 m + m bytes of state with the whole replay ring,
// in place of the sections) still load. Files are written atomically. Loading a truncated,
// corrupted, foreign or mismatched file (a section's name, order or size unlike this
// build's layout), or one whose networks hold non-finite weights, throws CheckpointError
// saying which.
#include <memory>
#include <stdexcept>
#include <string>

#include "core/rl/trainer.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr uint32_t kCheckpointVersion = 3;  // versions 1 and 2 are still read

// `run_record` is what the driver keeps about the run with the state, in the same atomic
// write (empty: nothing, as in version 1 files); loading hands it back when asked.
void save_checkpoint(Trainer& trainer, const std::string& path, const std::string& run_record = {});
std::unique_ptr<Trainer> load_checkpoint(const std::string& path, std::string* run_record = nullptr);

// The CRC-32 the file ends with, over `n` bytes (for tools that repair or build files).
uint32_t checkpoint_crc32(const void* data, size_t n);

// In-memory forms, for the browser (download and upload of a checkpoint file).
std::string checkpoint_bytes(Trainer& trainer, const std::string& run_record = {});
std::unique_ptr<Trainer> checkpoint_from_bytes(const std::string& bytes, std::string* run_record = nullptr);

}  // namespace rotorlab
