#pragma once
// Everything that defines a training run, as plain data: the algorithm and what every
// algorithm shares (steps, network shape, threads), the airframe, the MDP (with the
// ablation switches), each algorithm's hyperparameters in its own section, and the seed.
// Loaded from JSON for `rotorlab train --config` and the browser's settings; stored in
// every checkpoint.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/mdp/mdp_config.hpp"
#include "core/nn/activation.hpp"
#include "core/rl/sac_config.hpp"
#include "core/rl/td3_config.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/util/json_fields.hpp"

namespace rotorlab {

enum class Algorithm { td3, sac };
// Its name in the configuration ("algorithm": "td3"), also written into the policy header.
const char* algorithm_name(Algorithm a);

struct TrainingConfig {
  Algorithm algorithm = Algorithm::td3;
  // The reference training configuration's step count (reference §3, "total": 300001,
  // one past the paper's 300k), also the replay capacity in transitions. The paper's
  // numbers and the README's are for 300000 (`rotorlab train --steps 300000`).
  int64_t total_steps = 300001;
  int hidden_units = 64;  // two hidden layers for the actor and the critics
  nn::Activation activation = nn::Activation::fast_tanh;  // or exact tanh
  int threads = 2;  // 1 or 2: the updates' work (the twin critics, the actor's batch halves) split two ways
  // The stored rewards recomputed when the curriculum advances (an ablation of the
  // paper's, reference §4): the shared experience's (experience.hpp), every algorithm's.
  bool reward_recalculation = true;
  QuadrotorModel model = crazyflie_model();
  MdpConfig mdp;
  Td3Config td3;
  SacConfig sac;
  uint64_t seed = 1;
};

// The paper's training configuration (reference §2-3; configs/paper.json holds the same).
inline TrainingConfig paper_training_config() {
  TrainingConfig c;
  c.mdp = MdpConfig::paper();
  c.td3 = Td3Config::paper();
  return c;
}

// The tracking recipe: configs/tracking.json (compiled in) over the defaults. It tracks
// the fast figure eights the recipe loses (docs/results.md, "Tracking at 3.5 s").
TrainingConfig tracking_training_config();

// A configuration field that cannot be (json_fields.hpp): names the field as a dotted path
// ("mdp.action_history"), so a caller can point into its own file (the sweep file's lines).
using ConfigError = FieldError;

// Every field is written. Reading starts from the defaults and overrides what the JSON
// names: {"seed": 3, "total_steps": 100000, "mdp": {"action_history": 0}, "td3": {...}};
// files of the earlier layout (total_steps, hidden_units, activation and parallel_critics
// inside "td3", reward_recalculation and exploration_noise_decay inside "mdp") read as
// their fields of today;
// "model" is a preset's name ("crazyflie_brushless", model_presets.hpp) or a complete
// model (quadrotor_model_json.hpp); it is written as the complete model. Unknown fields, wrong
// types and invalid values throw ConfigError naming the field.
nlohmann::json training_config_to_json(const TrainingConfig& config);
TrainingConfig training_config_from_json(const nlohmann::json& json);
TrainingConfig load_training_config_file(const std::string& path);
// A configuration a run wrote (its config.json, a checkpoint's). Fields rotorlab gained
// since are absent from an older run's file: they take the value that reproduces what that
// run trained with (none of them existed, so off), not today's defaults.
TrainingConfig saved_training_config_from_json(const nlohmann::json& json);

// The configuration with `overrides` (JSON of the same form) applied on top, e.g. the
// conditions a policy is evaluated under ({"mdp": {"rotor_delay": true}}); unknown
// fields and invalid values throw ConfigError as training_config_from_json does.
TrainingConfig with_overrides(const TrainingConfig& config, const nlohmann::json& overrides);

// The airframe and MDP a trained policy is evaluated under: its training configuration
// under the paper's conditions (under_paper_conditions: the effects an ablation or a
// recipe left out of training are put back, as the real drone has them), with
// `overrides` applied on top ({"mdp": {...}, "model": {...}}). The policy's observation
// must stay the same (no change to mdp.action_history). Throws ConfigError.
struct EvaluationSetting {
  QuadrotorModel model;
  MdpConfig mdp;
};
EvaluationSetting evaluation_setting(const TrainingConfig& trained, const nlohmann::json& overrides);

// Throws ConfigError if the values cannot make a run (e.g. a zero batch size, a negative
// noise) or would not fit in memory (the sizes below).
void validate(const TrainingConfig& config);

// The replay buffer keeps every transition (about 210 bytes each): 10^8 steps are ~26 GB.
constexpr int64_t kMaxTotalSteps = 100'000'000;
constexpr int kMaxBatchSize = 65536;
constexpr int kMaxHiddenUnits = 4096;

}  // namespace rotorlab
