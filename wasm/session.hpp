#pragma once
// The browser trainer's C++ side: one training run and everything the page asks of it,
// over the core (Td3, evaluation, checkpoints, policy export). Plain C++ with no
// Emscripten in it, so the same class runs natively for the comparison with the
// WebAssembly build; wasm/exports.cpp puts a C interface over it for JavaScript.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/initial_state.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/td3.hpp"
#include "core/training_config.hpp"

namespace rotorlab::web {

// Values per frame of a flight: position (3, m, world), orientation (4, w x y z),
// rotor speeds (4, RPM).
constexpr int kFrameValues = 11;

// Flights of the deterministic current policy, frame-major per drone:
// frames[(drone * (steps + 1) + t) * kFrameValues + k], t = 0 the initial state.
// A drone that leaves the position box stops there: its later frames repeat the last one
// and length[drone] (frames actually flown, initial included) says where.
struct Rollout {
  int drones = 0;
  int steps = 0;
  std::vector<int> length;
  std::vector<float> frames;
};

// The figure-eight of reference §5: p(t) = scale (cos(2 pi t / T), sin(4 pi t / T) / 2, 0)
// around the origin, the policy fed the offsets to p(t) and v(t), clipped.
struct TrackingOptions {
  float period = 5.5f;  // s
  float scale = 1.0f;   // m
  int laps = 2;
  float position_clip = 0.5f;  // m, per axis
  float velocity_clip = 2.0f;  // m/s, per axis
  float lost_distance = 1.5f;  // m from the reference: the flight is counted as lost
  uint64_t seed = 1;           // observation noise and disturbance
};

struct TrackingResult {
  Rollout flight;                  // one drone
  std::vector<float> reference;    // 3 per frame, same frames as the flight
  double rmse = 0;                 // m, over all frames flown
  double rmse_after_first_lap = 0; // m, the transient from the start excluded (0 if lost before)
  bool lost = false;
};

class TrainerSession {
 public:
  // `config_json` is a TrainingConfig JSON (see training_config.hpp); missing fields take
  // the defaults. Throws ConfigError (or nlohmann's parse error) naming what is wrong.
  // With `threads` false the critics update one after the other whatever the JSON says.
  explicit TrainerSession(const std::string& config_json, bool threads = false);
  // Continues a run from checkpoint bytes (checkpoint.hpp); throws CheckpointError.
  static std::unique_ptr<TrainerSession> from_checkpoint(const std::string& bytes);

  int64_t run(int64_t steps) { return td3_->run(steps); }
  int64_t step() const { return td3_->step(); }
  int64_t total_steps() const { return td3_->config().total_steps; }
  bool finished() const { return td3_->finished(); }
  uint64_t seed() const { return td3_->seed(); }
  const Td3& trainer() const { return *td3_; }
  std::string config_json() const;

  EvaluationResult evaluate(int episodes, uint64_t seed) const;
  // From the training initial-state distribution (noise and disturbances as configured).
  Rollout rollout_sampled(int drones, int steps, uint64_t seed) const;
  // From given starts, disturbances included; observation noise drawn from `seed`.
  Rollout rollout(const std::vector<EpisodeStart>& starts, int steps, uint64_t seed) const;
  TrackingResult figure_eight(const TrackingOptions& options) const;

  std::string export_header() const;
  std::string checkpoint();

 private:
  explicit TrainerSession(std::unique_ptr<Td3> td3);
  std::unique_ptr<Td3> td3_;
};

// The reference point and velocity of the figure-eight at time t.
void figure_eight_reference(float t, float period, float scale, float position[3], float velocity[3]);

}  // namespace rotorlab::web
