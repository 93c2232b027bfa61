#pragma once
// The reward's settings, one struct (the reward itself is reward.hpp):
//   reward = -scale * cost + constant,
//   cost = Cp |p|^2 + Cq (1 - q_w^2) + Cv |v|^2 + Cw |w|^2 + Ca |a - action_baseline|^2
//          + position_norm_weight |p|,
// with the weights C following the curriculum `weights`. Defaults are rotorlab's recipe;
// MdpConfig::paper() sets the paper's.
#include <cstdint>

namespace rotorlab {

struct RewardWeights {
  float position;
  float orientation;
  float linear_velocity;
  float angular_velocity;
  float action;
  bool operator==(const RewardWeights& o) const {
    return position == o.position && orientation == o.orientation && linear_velocity == o.linear_velocity &&
           angular_velocity == o.angular_velocity && action == o.action;
  }
};

struct CurriculumConfig {
  RewardWeights initial{5.0f, 5.0f, 0.01f, 0.0f, 0.01f};
  RewardWeights target{40.0f, 5.0f, 1.0f, 0.0f, 1.0f};
  // Applied every `interval` steps, capped at target. The recipe holds the position
  // weight at its start (the paper: x1.2): policies of the late state whose position
  // weight stops growing fly a late position and velocity better (docs/results.md,
  // "Flight readiness").
  RewardWeights factor{1.0f, 1.0f, 1.4f, 1.0f, 1.4f};
  int64_t interval = 100000;
};

// The action the reward's action cost is centred on: the model's hover action (JSON
// "hover"; the default, so another airframe is not pulled towards the Crazyflie's 0.334),
// or a fixed value (the paper's 0.334, JSON a number). Environments resolve it from their
// model (mdp_for_model.hpp).
struct ActionBaseline {
  bool hover = true;
  float value = 0.0f;  // when !hover
  bool operator==(const ActionBaseline& o) const { return hover == o.hover && (hover || value == o.value); }
};

struct RewardConfig {
  float scale = 0.5f;
  float constant = 3.0f;
  ActionBaseline action_baseline;
  // cost += w |p|: |p|^2 has no gradient at the setpoint, so a 10 cm offset costs almost
  // nothing; the norm keeps pulling until the drone is on it. 0: the paper's reward.
  float position_norm_weight = 5.0f;
  CurriculumConfig weights;
};

}  // namespace rotorlab
