#pragma once
// Checkpoints: everything a run needs to continue bit for bit (networks, optimiser
// moments, replay buffer, curriculum, random generators, environment, step), in a
// versioned binary format:
//   "ROTORLAB-CHECKPOINT\n", u32 version, u64 n + n bytes of TrainingConfig JSON,
//   u64 m + m bytes of state, u32 CRC-32 of all that precedes it.
// Files are written atomically. Loading a truncated, corrupted, foreign or mismatched
// file throws CheckpointError saying which.
#include <memory>
#include <stdexcept>
#include <string>

#include "core/rl/td3.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

constexpr uint32_t kCheckpointVersion = 1;

void save_checkpoint(Td3& td3, const std::string& path);
std::unique_ptr<Td3> load_checkpoint(const std::string& path);

// In-memory forms, for the browser (download and upload of a checkpoint file).
std::string checkpoint_bytes(Td3& td3);
std::unique_ptr<Td3> checkpoint_from_bytes(const std::string& bytes);

}  // namespace rotorlab
