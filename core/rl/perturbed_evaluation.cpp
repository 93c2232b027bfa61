#include "core/rl/perturbed_evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "core/mdp/model_randomisation.hpp"
#include "core/rl/evaluation.hpp"

namespace rotorlab {

PerturbedEvaluation evaluate_perturbed(const nn::Mlp<float>& actor, const QuadrotorModel& model, const MdpConfig& mdp,
                                       double spread, int models, int episodes_per_model, uint64_t seed,
                                       uint64_t model_seed) {
  PerturbedEvaluation r;
  r.spread = spread;
  r.models = models;
  r.episodes_per_model = episodes_per_model;
  r.worst_model_hover_survival = 1;
  Rng draws(model_seed, 0);
  int with_survivors = 0;
  for (int k = 0; k < models; ++k) {
    const QuadrotorModel perturbed = perturbed_model(model, static_cast<float>(spread), draws);
    const uint64_t flights = seed + static_cast<uint64_t>(k);
    const HoverResult h = hover_test(actor, perturbed, mdp, episodes_per_model, flights);
    const EvaluationResult e = evaluate_policy(actor, perturbed, mdp, episodes_per_model, flights);
    r.hover_survival += h.survival / models;
    r.worst_model_hover_survival = std::min(r.worst_model_hover_survival, h.survival);
    r.episode_length_mean += e.length_mean / models;
    if (h.survival > 0) {
      ++with_survivors;
      r.hover_position_error_m += h.position_error_m;
      r.hover_position_error_xy_m += h.position_error_xy_m;
    }
  }
  r.hover_position_error_m = with_survivors ? r.hover_position_error_m / with_survivors : INFINITY;
  r.hover_position_error_xy_m = with_survivors ? r.hover_position_error_xy_m / with_survivors : INFINITY;
  return r;
}

nlohmann::json perturbed_evaluation_to_json(const PerturbedEvaluation& r) {
  const auto finite_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"spread", r.spread},
          {"models", r.models},
          {"episodes_per_model", r.episodes_per_model},
          {"hover_survival", r.hover_survival},
          {"worst_model_hover_survival", r.worst_model_hover_survival},
          {"hover_position_error_m", finite_or_null(r.hover_position_error_m)},
          {"hover_position_error_xy_m", finite_or_null(r.hover_position_error_xy_m)},
          {"episode_length_mean", r.episode_length_mean}};
}

}  // namespace rotorlab
