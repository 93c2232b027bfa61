#pragma once
// The browser trainer's C++ side: one training run and everything the page asks of it,
// over the core (the trainer, evaluation, checkpoints, policy export). Plain C++ with no
// Emscripten in it, so the same class runs natively for the comparison with the
// WebAssembly build; wasm/exports.cpp puts a C interface over it for JavaScript.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/control/live_flight.hpp"
#include "core/mdp/initial_state.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/readiness.hpp"
#include "core/rl/trainer.hpp"
#include "core/rl/training_config.hpp"
#include "core/rl/training_run.hpp"

namespace rotorlab::web {

// Values per frame of a flight: position (3, m, world), orientation (4, w x y z),
// rotor speeds (4, RPM).
constexpr int kFrameValues = 11;
// Values per given start of a rollout (rl_rollout): position (3), orientation (w x y z),
// linear velocity (3), angular velocity (3, body), disturbance force (3, N) and torque
// (3, N m).
constexpr int kStartValues = 19;
// A live flight's frame (TrainerSession::live_frame): kLiveHeaderValues, then
// kLiveDroneValues per drone.
//   header: seconds flown, setpoint (3, m), the formation's centre on its way there (3), drones
//   drone:  a flight frame (kFrameValues), its reference (3), lost (1 or 0), distance to the
//           reference (m), its last push's outcome (PushState as a number), peak error (m)
//           and seconds since the push
constexpr int kLiveHeaderValues = 8;
constexpr int kLiveDroneValues = kFrameValues + 8;
// Values per sample of a live flight's log (TrainerSession::live_log): seconds flown, then
// kLiveLogValues (live_flight.hpp).
constexpr int kLiveLogRowValues = 1 + kLiveLogValues;
// The page's default run: the paper's 300k steps.
constexpr int64_t kDefaultTotalSteps = 300000;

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

// The figure-eight of reference §5 flown by the current policy, by the core's tracker
// (core/control/tracking.hpp, the same flight as `rotorlab track`): level at the first
// point, 2 s of hover, then `cycles` periods, the policy fed the clipped offsets.
struct FigureEightOptions {
  double period = 5.5;  // s
  double scale = 1.0;   // m
  int cycles = 4;
  uint64_t seed = 1;    // observation noise
};

struct FigureEightFlight {
  Rollout flight;                // one drone, the start and every step
  std::vector<float> reference;  // 3 per frame, same frames as the flight
  double rmse = 0, rmse_xy = 0;  // m, over the cycles (after the hover); infinite after a crash
  bool crashed = false;
};

class TrainerSession {
 public:
  // `config_json` is a TrainingConfig JSON (see training_config.hpp); missing fields take
  // the defaults. Throws ConfigError (or nlohmann's parse error) naming what is wrong.
  // With `threads` false the critics update one after the other whatever the JSON says.
  explicit TrainerSession(const std::string& config_json, bool threads = false);
  // Continues a run from checkpoint bytes (checkpoint.hpp); throws CheckpointError.
  static std::unique_ptr<TrainerSession> from_checkpoint(const std::string& bytes);

  int64_t run(int64_t steps) { return trainer_->run(steps); }
  // The train-and-evaluate loop (training_run.hpp): evaluations every `interval` steps
  // (kDefaultEvaluationInterval until set) and at the end, and whether the run ends once
  // it flies; train(n) stops at the next evaluation and says whether it is due.
  void set_schedule(int64_t interval, bool until_flying) { run_ = TrainingRun(*trainer_, interval, until_flying); }
  bool train(int64_t steps) { return run_.train(steps); }
  int64_t step() const { return trainer_->step(); }
  int64_t total_steps() const { return trainer_->config().total_steps; }
  // The budget is spent, or the run trains until it flies and has flown.
  bool finished() const { return run_.finished(); }
  // The flight check's part of the loop (TrainingRun::evaluated, start_flight_check, checked).
  bool evaluated(const EvaluationResult& curve) { return run_.evaluated(curve); }
  std::unique_ptr<FlightCheck> start_flight_check() const { return run_.start_flight_check(); }
  void checked(const FlightCheckResult& check, double seconds) { run_.checked(check, seconds); }
  const std::optional<FlightRecord>& flight() const { return run_.flight(); }
  int64_t kept_step() const { return run_.kept_step(); }
  uint64_t seed() const { return trainer_->seed(); }
  const Trainer& trainer() const { return *trainer_; }
  // The helper thread's tasks the training thread ran itself (WorkerThread::taken_back).
  long helper_tasks_taken_back() const { return trainer_->helper().taken_back(); }
  std::string config_json() const;

  // The current policy in the training model and MDP, whole or in pieces.
  EvaluationResult evaluate(int episodes, uint64_t seed) const { return run_.evaluate(episodes, seed); }
  std::unique_ptr<PolicyEvaluation> start_evaluation(int episodes, uint64_t seed) const {
    return run_.start_evaluation(episodes, seed);
  }
  // Rollouts fly the setting every policy is judged in (under_paper_conditions: the
  // paper's starts, noise and disturbances, the state on time), so the view shows what the
  // curves measure whatever the recipe trains with.
  Rollout rollout_sampled(int drones, int steps, uint64_t seed) const;
  // From given starts, disturbances included; observation noise drawn from `seed`.
  Rollout rollout(const std::vector<EpisodeStart>& starts, int steps, uint64_t seed) const;
  FigureEightFlight figure_eight(const FigureEightOptions& options) const;

  // The current policy flying live toward a setpoint (live_flight.hpp): start_live begins a
  // new flight (throws std::invalid_argument on a bad count or spacing), live() is null
  // before. The policy is the training's own: it flies on as the training changes it.
  void start_live(int drones, double spacing_m, uint64_t seed);
  void stop_live() { live_.reset(); }
  LiveFlight* live() { return live_.get(); }
  // The flight's frame now (see kLiveHeaderValues), in a buffer kept for it.
  const std::vector<float>& live_frame();
  // The log: samples x drones x kLiveLogRowValues, drone-major (every sample of drone 0 first).
  std::vector<float> live_log() const;

  // The flight readiness suite on the kept policy, in pieces: `suite_json` a suite file's
  // text (readiness.hpp), empty for configs/readiness.json. Throws ConfigError naming the field.
  std::unique_ptr<ReadinessRun> start_readiness(const std::string& suite_json);
  // The lines the header's comment block carries from now on (readiness_notes).
  void set_header_notes(std::vector<std::string> notes) { header_notes_ = std::move(notes); }

  // The kept policy's header (TrainingRun::kept_policy: a run that never flew keeps its best).
  std::string export_header() const;
  std::string checkpoint();

 private:
  explicit TrainerSession(std::unique_ptr<Trainer> trainer);
  std::unique_ptr<Trainer> trainer_;
  TrainingRun run_;
  std::vector<std::string> header_notes_;
  std::unique_ptr<LiveFlight> live_;
  std::vector<float> live_frame_;
};


}  // namespace rotorlab::web
