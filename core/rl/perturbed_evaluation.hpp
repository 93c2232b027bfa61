#pragma once
// How a policy copes with a wrong model (`rotorlab eval --perturb S`): it flies the hover
// test and evaluation episodes on `models` airframes, each the evaluation model with every
// parameter multiplied by its own factor from [1 - S, 1 + S] (perturbed_model,
// model_randomisation.hpp). The models come from a fixed seed, so every policy meets the
// same ones.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "core/mdp/mdp_config.hpp"
#include "core/nn/mlp.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

constexpr int kMaxPerturbedModels = 10000;

struct PerturbedEvaluation {
  double spread = 0;
  int models = 0, episodes_per_model = 0;
  double hover_survival = 0;              // over all hover flights of all models
  double worst_model_hover_survival = 0;  // the model the policy does worst on
  double hover_position_error_m = 0;      // mean over the models with survivors
  double hover_position_error_xy_m = 0;
  double episode_length_mean = 0;         // evaluation episodes, all models
};

// The models are drawn from Rng(model_seed, 0), one after the other; each model's flights
// use seed + its index.
PerturbedEvaluation evaluate_perturbed(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                       double spread, int models, int episodes_per_model, uint64_t seed,
                                       uint64_t model_seed = 20261215);

// The one JSON spelling (`rotorlab eval --json`, "perturbed": [...]).
nlohmann::json perturbed_evaluation_to_json(const PerturbedEvaluation& r);

}  // namespace rotorlab
