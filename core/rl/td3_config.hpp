#pragma once
// Every TD3 hyperparameter in one struct (reference §3); defaults are rotorlab's recipe,
// Td3Config::paper() the reference training configuration and parameter_sheet() the
// supplementary sheet's values where they differ from it. Plain data: the trainer is td3.hpp.
// What every algorithm shares (steps, network shape, threads) is TrainingConfig's.
#include <cstdint>

#include "core/nn/adam.hpp"

namespace rotorlab {

struct Td3Config {
  static nn::AdamConfig recipe_optimizer() {
    nn::AdamConfig c;
    c.learning_rate = 3e-3;
    return c;
  }

  // Learning rates 3e-3 (the reference: 1e-3) and Polyak 0.98 (0.995): the recipe learns
  // to fly in fewer updates (docs/results.md, "Time to a flying policy").
  nn::AdamConfig actor_optimizer = recipe_optimizer();  // betas 0.9/0.999, eps 1e-8, wd 1e-4
  nn::AdamConfig critic_optimizer = recipe_optimizer();
  int batch_size = 256;
  float gamma = 0.99f;
  float polyak = 0.98f;
  int critic_interval = 10;  // env steps between critic updates (sheet: 20)
  int actor_interval = 20;   // policy delay
  float target_noise = 0.2f;  // target policy smoothing (sheet: 0.5)
  float target_noise_clip = 0.5f;
  float exploration_noise = 0.5f;  // the sheet's; the paper's configuration: 0.1
  bool exploration_noise_decay = true;  // an ablation of the paper's (reference §4)
  float exploration_decay = 0.9f;  // applied every decay interval from decay start
  int64_t exploration_decay_start = 500000;
  int64_t exploration_decay_interval = 100000;
  // Both learning rates fall linearly from learning_rate_decay_start (a fraction of
  // total_steps) to final_learning_rate_scale of their value at the last step, so the
  // policy a run of fixed length ends on has settled instead of being wherever its last
  // updates left it. A start of 1: constant learning rates, as the paper trains. The
  // recipe's decay is what lets a policy of the late state settle (docs/results.md,
  // "Flight readiness"); a run stopped at its first flight ends before it starts.
  float learning_rate_decay_start = 0.3f;
  float final_learning_rate_scale = 0.02f;

  // The factor on both learning rates for the update after `step` of `total_steps`.
  double learning_rate_scale(int64_t step, int64_t total_steps) const {
    const double from = double(learning_rate_decay_start) * double(total_steps);
    if (double(step) <= from) return 1.0;
    return 1.0 - (1.0 - double(final_learning_rate_scale)) * (double(step) - from) / (double(total_steps) - from);
  }
  // Steps before the first critic and actor updates (the reference: 15000 and 30000): a
  // third of the reference's, which flies sooner (docs/results.md, "Time to a flying policy").
  int64_t critic_warmup = 5000;
  int64_t actor_warmup = 10000;
  // Both critics regress on one batch towards one target (TD3 as published): the target
  // action and both target critics are computed once per update, not once per critic,
  // which is 30% of a critic update's arithmetic. false: each critic samples a batch of
  // its own and targets it with both target critics, as the paper's code does.
  bool shared_critic_batch = true;
  // The trained policy (evaluated, exported, flown) is the Polyak average of the actor
  // that TD3 keeps as its target actor, an average over its last ~1/(1 - polyak) updates;
  // false: the online actor, as the reference deploys it. Training is the same either way.
  bool deploy_polyak_actor = true;

  // The paper's training configuration (reference §3), where rotorlab's recipe differs:
  // its exploration noise of 0.1 leaves one seed in five still learning at 300k steps.
  static Td3Config paper() {
    Td3Config c;
    c.actor_optimizer = nn::AdamConfig{};
    c.critic_optimizer = nn::AdamConfig{};
    c.polyak = 0.995f;
    c.critic_warmup = 15000;
    c.actor_warmup = 30000;
    c.exploration_noise = 0.1f;
    c.shared_critic_batch = false;
    c.learning_rate_decay_start = 1.0f;  // constant learning rates
    c.final_learning_rate_scale = 1.0f;
    return c;
  }
  // The supplementary parameter sheet's values where they differ from the configuration.
  static Td3Config parameter_sheet() {
    Td3Config c = paper();
    c.critic_interval = 20;
    c.target_noise = 0.5f;
    c.exploration_noise = 0.5f;
    return c;
  }
};

}  // namespace rotorlab
