#pragma once
// How well a policy flies (reference §3, "Evaluation"): the deterministic policy on a
// batch of episodes from the training initial distribution with the target reward
// weights, one batched forward pass per step; and the hover test: level start at the
// origin (velocities, noise and disturbances still sampled), 20 s of flight.
// Given a helper thread (enabled, idle: the trainer's own between updates), each flies
// half of the batch's lanes there, with the same numbers as without it.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/mdp/mdp_config.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/worker_thread.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

// Episodes of one evaluation or hover test are flown as one batch, held in memory at once.
constexpr int kMaxEvaluationEpisodes = 100000;

struct EvaluationResult {
  int episodes = 0;
  double length_mean = 0, length_std = 0;
  double return_mean = 0, return_std = 0;
};

// The one JSON spelling of an evaluation (`rotorlab eval --json`, the browser, the
// native reference): episodes, episode_length_mean, episode_length_std, return_mean,
// return_std.
nlohmann::json evaluation_to_json(const EvaluationResult& r);

struct HoverResult {
  int episodes = 0;
  double survival = 0;          // fraction that stays inside the position box for the whole flight
  double position_error_m = 0;  // mean |p| over the last half of the flight, survivors only
  double position_error_xy_m = 0;  // the same in the horizontal plane (the paper's flight metric)
};

struct PolicyFlight;  // evaluation.cpp: the batch the policy flies

// evaluate_policy in pieces: advance(n) flies n more steps of the same batch, so a caller
// with a time budget (the browser's worker) can interleave it with training; the result
// equals evaluate_policy's number for number. It owns a copy of the actor, so training
// may go on while this snapshot is evaluated.
class PolicyEvaluation {
 public:
  PolicyEvaluation(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                   uint64_t seed, WorkerThread* helper = nullptr);
  ~PolicyEvaluation();
  // Flies up to `steps` more steps; true once every episode has ended.
  bool advance(int steps);
  bool done() const;
  EvaluationResult result() const;

 private:
  nn::Mlp<float> actor_;
  MdpConfig mdp_;
  std::unique_ptr<PolicyFlight> flight_;
  std::vector<double> length_, total_;
};

EvaluationResult evaluate_policy(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                 int episodes, uint64_t seed, WorkerThread* helper = nullptr);

// The hover test's flight length: 20 s of the paper's 100 Hz control.
constexpr int kHoverTestSteps = 2000;

// hover_test in pieces, as PolicyEvaluation is evaluate_policy's: the same numbers.
class HoverTest {
 public:
  HoverTest(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
            uint64_t seed, int steps = kHoverTestSteps, WorkerThread* helper = nullptr);
  ~HoverTest();
  bool advance(int steps);
  bool done() const;
  HoverResult result() const;

 private:
  nn::Mlp<float> actor_;
  MdpConfig mdp_;
  int steps_;
  std::unique_ptr<PolicyFlight> flight_;
  std::vector<double> error_, error_xy_, samples_;
  std::vector<uint8_t> crashed_;
};

HoverResult hover_test(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                       uint64_t seed, int steps = kHoverTestSteps, WorkerThread* helper = nullptr);

}  // namespace rotorlab
