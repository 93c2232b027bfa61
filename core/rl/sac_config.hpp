#pragma once
// Every SAC hyperparameter in one struct (Haarnoja et al. 2018, with the learned
// temperature of their second paper); the trainer is sac.hpp. Defaults follow TD3's recipe
// where the two algorithms share a meaning (batch, discount, Polyak averaging, update
// intervals and warm-up: the same amount of learning per environment step).
#include <cstdint>

#include "core/nn/adam.hpp"
#include "core/rl/td3_config.hpp"

namespace rotorlab {

struct SacConfig {
  nn::AdamConfig actor_optimizer = Td3Config::recipe_optimizer();
  nn::AdamConfig critic_optimizer = Td3Config::recipe_optimizer();
  // The temperature's optimiser, on log(alpha); no weight decay on a temperature.
  nn::AdamConfig temperature_optimizer = [] {
    nn::AdamConfig c = Td3Config::recipe_optimizer();
    c.weight_decay = 0;
    return c;
  }();
  int batch_size = 256;
  float gamma = 0.99f;
  float polyak = 0.98f;
  int critic_interval = 10;  // env steps between critic updates
  int actor_interval = 20;   // env steps between actor (and temperature) updates
  int64_t critic_warmup = 5000;
  int64_t actor_warmup = 10000;
  float initial_temperature = 0.1f;  // alpha, the entropy bonus's weight, at the start
  bool learn_temperature = true;
  // The entropy the temperature steers the policy towards, in nats: -|A| (the papers'), a
  // Gaussian of about 0.24 std per action before the squashing.
  float target_entropy = -4.0f;
  // The actor's log standard deviation, squashed into [min, max] (a bounded, smooth
  // parametrisation: log_std = min + (max - min) (tanh(x) + 1) / 2).
  float log_std_min = -5.0f;
  float log_std_max = 2.0f;
};

}  // namespace rotorlab
