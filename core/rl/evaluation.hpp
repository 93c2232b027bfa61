#pragma once
// How well a policy flies (reference §3, "Evaluation"): the deterministic policy on a
// batch of episodes from the training initial distribution with the target reward
// weights, one batched forward pass per step; and the hover test: level start at the
// origin (velocities, noise and disturbances still sampled), 20 s of flight.
#include <cstdint>

#include "core/mdp_config.hpp"
#include "core/nn/mlp.hpp"
#include "core/quadrotor_model.hpp"

namespace rotorlab {

struct EvaluationResult {
  int episodes = 0;
  double length_mean = 0, length_std = 0;
  double return_mean = 0, return_std = 0;
};

struct HoverResult {
  int episodes = 0;
  double survival = 0;          // fraction that stays inside the position box for the whole flight
  double position_error_m = 0;  // mean |p| over the last half of the flight, survivors only
};

EvaluationResult evaluate_policy(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                 int episodes, uint64_t seed);

HoverResult hover_test(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp, int episodes,
                       uint64_t seed, int steps = 2000);

}  // namespace rotorlab
