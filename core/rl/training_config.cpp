#include "core/rl/training_config.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "core/mdp/mdp_config_json.hpp"
#include "core/sim/model_presets.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "core/util/json_fields.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

using nlohmann::json;

// The field lists (core/util/json_fields.hpp), in the namespaces of their structs so that
// the JSON reader finds them: the optimiser's, the trainers' sections, the run's own.
namespace nn {
template <class V>
void visit_fields(AdamConfig& c, V&& v) {
  v("learning_rate", c.learning_rate);
  v("beta1", c.beta1);
  v("beta2", c.beta2);
  v("epsilon", c.epsilon);
  v("weight_decay", c.weight_decay);
}

json field_to_json(const Activation& a) {
  return a == Activation::fast_tanh ? "fast_tanh" : a == Activation::tanh ? "tanh" : "identity";
}
void field_from_json(const json& v, const std::string& field, Activation& a) {
  if (v == "fast_tanh") a = Activation::fast_tanh;
  else if (v == "tanh") a = Activation::tanh;
  else field_error(field, "must be \"fast_tanh\" or \"tanh\", got " + v.dump());
}
}  // namespace nn

const char* algorithm_name(Algorithm a) { return a == Algorithm::sac ? "sac" : "td3"; }

json field_to_json(const Algorithm& a) { return algorithm_name(a); }
void field_from_json(const json& v, const std::string& field, Algorithm& a) {
  if (v == "td3") a = Algorithm::td3;
  else if (v == "sac") a = Algorithm::sac;
  else field_error(field, "must be \"td3\" or \"sac\", got " + v.dump());
}

template <class V>
void visit_run_settings(TrainingConfig& c, V&& v) {
  v("algorithm", c.algorithm);
  v("total_steps", c.total_steps);
  v("hidden_units", c.hidden_units);
  v("activation", c.activation);
  v("threads", c.threads);
  v("reward_recalculation", c.reward_recalculation);
}

template <class V>
void visit_fields(SacConfig& c, V&& v) {
  v("actor_optimizer", c.actor_optimizer);
  v("critic_optimizer", c.critic_optimizer);
  v("temperature_optimizer", c.temperature_optimizer);
  v("batch_size", c.batch_size);
  v("gamma", c.gamma);
  v("polyak", c.polyak);
  v("critic_interval", c.critic_interval);
  v("actor_interval", c.actor_interval);
  v("critic_warmup", c.critic_warmup);
  v("actor_warmup", c.actor_warmup);
  v("initial_temperature", c.initial_temperature);
  v("learn_temperature", c.learn_temperature);
  v("target_entropy", c.target_entropy);
  v("log_std_min", c.log_std_min);
  v("log_std_max", c.log_std_max);
}

template <class V>
void visit_fields(Td3Config& c, V&& v) {
  v("actor_optimizer", c.actor_optimizer);
  v("critic_optimizer", c.critic_optimizer);
  v("batch_size", c.batch_size);
  v("gamma", c.gamma);
  v("polyak", c.polyak);
  v("critic_interval", c.critic_interval);
  v("actor_interval", c.actor_interval);
  v("target_noise", c.target_noise);
  v("target_noise_clip", c.target_noise_clip);
  v("exploration_noise", c.exploration_noise);
  v("exploration_noise_decay", c.exploration_noise_decay);
  v("exploration_decay", c.exploration_decay);
  v("exploration_decay_start", c.exploration_decay_start);
  v("exploration_decay_interval", c.exploration_decay_interval);
  v("learning_rate_decay_start", c.learning_rate_decay_start);
  v("final_learning_rate_scale", c.final_learning_rate_scale);
  v("critic_warmup", c.critic_warmup);
  v("actor_warmup", c.actor_warmup);
  v("shared_critic_batch", c.shared_critic_batch);
  v("deploy_polyak_actor", c.deploy_polyak_actor);
}

namespace {

// Files of the earlier layouts kept the run-wide settings in "td3" (the threads as
// "parallel_critics", true for two), two training switches and the reward's settings
// loose in "mdp": each moves to where it is read now.
json in_current_layout(json j) {
  if (!j.is_object()) return j;
  static const std::pair<const char*, const char*> moves[] = {
      {"/td3/total_steps", "/total_steps"},
      {"/td3/hidden_units", "/hidden_units"},
      {"/td3/activation", "/activation"},
      {"/td3/parallel_critics", "/threads"},
      {"/mdp/reward_recalculation", "/reward_recalculation"},
      {"/mdp/exploration_noise_decay", "/td3/exploration_noise_decay"},
      {"/mdp/reward_scale", "/mdp/reward/scale"},
      {"/mdp/reward_constant", "/mdp/reward/constant"},
      {"/mdp/action_baseline", "/mdp/reward/action_baseline"},
      {"/mdp/position_norm_weight", "/mdp/reward/position_norm_weight"},
      {"/mdp/reward_weights", "/mdp/reward/weights"}};
  const auto dotted = [](const json::json_pointer& p) {
    std::string out = p.to_string().substr(1);
    std::replace(out.begin(), out.end(), '/', '.');
    return out;
  };
  for (const auto& [from_text, to_text] : moves) {
    const json::json_pointer from(from_text), to(to_text);
    const json& section = j.value(from.parent_pointer(), json());
    if (!section.is_object() || !section.contains(from.back())) continue;  // a section's own check names a bad one
    // Every object on the way to the new place must be one (or absent).
    bool placeable = true;
    for (json::json_pointer p = to.parent_pointer(); !p.empty(); p = p.parent_pointer())
      placeable = placeable && (!j.contains(p) || j[p].is_object());
    if (!placeable) continue;
    if (j.contains(to)) field_error(dotted(from), "is \"" + dotted(to) + "\" now, which the file gives too; keep that one");
    json value = j[from];
    if (from.back() == "parallel_critics") {
      if (!value.is_boolean()) field_error(dotted(from), "must be true or false, got " + value.dump());
      value = value.get<bool>() ? 2 : 1;
    }
    j[to] = value;
    j[from.parent_pointer()].erase(from.back());
  }
  return j;
}

}  // namespace

TrainingConfig saved_training_config_from_json(const json& j) {
  json filled = in_current_layout(j);
  if (filled.is_object() && filled.contains("mdp") && filled["mdp"].is_object()) {
    for (const char* added : {"position_integral_gain", "short_episode_steps", "observation_delay", "position_velocity_delay"})
      if (!filled["mdp"].contains(added)) filled["mdp"][added] = 0;
    if (!filled["mdp"].contains("random_observation_delay")) filled["mdp"]["random_observation_delay"] = false;
    json& reward = filled["mdp"]["reward"];
    if (reward.is_null()) reward = json::object();
    if (reward.is_object() && !reward.contains("position_norm_weight")) reward["position_norm_weight"] = 0;
  }
  if (filled.is_object() && filled.contains("td3") && filled["td3"].is_object()) {
    // Constant learning rates: a start of 1 and a scale of 1.
    for (const char* added : {"learning_rate_decay_start", "final_learning_rate_scale"})
      if (!filled["td3"].contains(added)) filled["td3"][added] = 1;
  }
  return training_config_from_json(filled);
}

json training_config_to_json(const TrainingConfig& config) {
  TrainingConfig c = config;
  json out = json::object();
  visit_run_settings(c, json_fields::Writer{out});
  out["seed"] = c.seed;
  out["model"] = model_to_json(c.model);
  out["mdp"] = mdp_config_to_json(c.mdp);
  out["td3"] = fields_to_json(c.td3);
  out["sac"] = fields_to_json(c.sac);
  return out;
}

TrainingConfig training_config_from_json(const json& file) {
  TrainingConfig c;
  std::set<std::string> known = {"seed", "model", "mdp", "td3", "sac"};
  visit_run_settings(c, [&](const char* name, auto&) { known.insert(name); });
  json_fields::Reader::check_known(file, "", known);
  const json j = in_current_layout(file);
  visit_run_settings(c, json_fields::Reader{j, ""});
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) field_error("seed", "must be a non-negative integer, got " + j["seed"].dump());
    c.seed = j["seed"].get<uint64_t>();
  }
  if (j.contains("model")) {
    // A preset's name ("crazyflie_brushless") or a complete model object.
    try {
      c.model = j["model"].is_string() ? model_preset(j["model"].get<std::string>()) : model_from_json(j["model"]);
    } catch (const ModelError& e) {
      throw ConfigError(e.what(), "model");
    }
  }
  if (j.contains("mdp")) mdp_config_from_json(j["mdp"], "mdp", c.mdp);
  if (j.contains("td3")) fields_from_json(j["td3"], "td3", c.td3);
  if (j.contains("sac")) fields_from_json(j["sac"], "sac", c.sac);
  validate(c);
  return c;
}

TrainingConfig with_overrides(const TrainingConfig& config, const json& overrides) {
  if (!overrides.is_object()) throw ConfigError("overrides must be an object, got " + overrides.dump());
  json merged = training_config_to_json(config);
  merged.merge_patch(in_current_layout(overrides));
  return training_config_from_json(merged);
}

EvaluationSetting evaluation_setting(const TrainingConfig& trained, const json& overrides) {
  if (!overrides.is_object()) throw ConfigError("evaluation overrides must be an object, got " + overrides.dump());
  for (const auto& item : overrides.items())
    if (item.key() != "mdp" && item.key() != "model")
      throw ConfigError("evaluation overrides change only \"mdp\" and \"model\", not \"" + item.key() + "\"", item.key());
  TrainingConfig judged = trained;
  judged.mdp = under_paper_conditions(trained.mdp);
  const TrainingConfig c = with_overrides(judged, overrides);
  if (c.mdp.actor_observation_dim() != trained.mdp.actor_observation_dim())
    throw ConfigError("config field \"mdp.action_history\": the evaluation must keep the policy's observation (" +
                          std::to_string(trained.mdp.action_history) + " actions of history)",
                      "mdp.action_history");
  return {c.model, c.mdp};
}

void validate(const TrainingConfig& c) {
  const auto positive = [](const char* field, double x) {
    if (!(x > 0)) field_error(field, "must be positive, got " + std::to_string(x));
  };
  const auto non_negative = [](const char* field, double x) {
    if (!(x >= 0)) field_error(field, "must not be negative, got " + std::to_string(x));
  };
  const auto unit_interval = [](const char* field, double x) {
    if (!(x >= 0 && x <= 1)) field_error(field, "must be in [0, 1], got " + std::to_string(x));
  };
  // Sizes are bounded so that a typo fails here, naming the field, instead of in an
  // allocation of the networks or the replay buffer.
  const auto at_most = [](const char* field, double x, double limit) {
    if (x > limit) field_error(field, "must be at most " + std::to_string(static_cast<int64_t>(limit)) + ", got " + std::to_string(static_cast<int64_t>(x)));
  };
  validate_mdp_config(c.mdp);
  positive("hidden_units", c.hidden_units);
  at_most("hidden_units", c.hidden_units, kMaxHiddenUnits);
  if (c.threads != 1 && c.threads != 2) field_error("threads", "must be 1 or 2, got " + std::to_string(c.threads));
  positive("td3.batch_size", c.td3.batch_size);
  at_most("td3.batch_size", c.td3.batch_size, kMaxBatchSize);
  positive("td3.critic_interval", c.td3.critic_interval);
  positive("td3.actor_interval", c.td3.actor_interval);
  positive("total_steps", static_cast<double>(c.total_steps));
  at_most("total_steps", static_cast<double>(c.total_steps), static_cast<double>(kMaxTotalSteps));
  positive("td3.exploration_decay_interval", static_cast<double>(c.td3.exploration_decay_interval));
  non_negative("td3.target_noise", c.td3.target_noise);
  non_negative("td3.target_noise_clip", c.td3.target_noise_clip);
  non_negative("td3.exploration_noise", c.td3.exploration_noise);
  unit_interval("td3.exploration_decay", c.td3.exploration_decay);
  unit_interval("td3.learning_rate_decay_start", c.td3.learning_rate_decay_start);
  unit_interval("td3.final_learning_rate_scale", c.td3.final_learning_rate_scale);
  for (const auto& [name, o] : {std::pair<std::string, const nn::AdamConfig&>{"td3.actor_optimizer", c.td3.actor_optimizer},
                                {"td3.critic_optimizer", c.td3.critic_optimizer},
                                {"sac.actor_optimizer", c.sac.actor_optimizer},
                                {"sac.critic_optimizer", c.sac.critic_optimizer},
                                {"sac.temperature_optimizer", c.sac.temperature_optimizer}}) {
    positive((name + ".learning_rate").c_str(), o.learning_rate);
    positive((name + ".epsilon").c_str(), o.epsilon);
    if (!(o.beta1 >= 0 && o.beta1 < 1)) field_error(name + ".beta1", "must be in [0, 1), got " + std::to_string(o.beta1));
    if (!(o.beta2 >= 0 && o.beta2 < 1)) field_error(name + ".beta2", "must be in [0, 1), got " + std::to_string(o.beta2));
    non_negative((name + ".weight_decay").c_str(), o.weight_decay);
  }
  unit_interval("td3.gamma", c.td3.gamma);
  unit_interval("td3.polyak", c.td3.polyak);
  if (c.td3.critic_warmup < 0) field_error("td3.critic_warmup", "must not be negative");
  if (c.td3.actor_warmup < 0) field_error("td3.actor_warmup", "must not be negative");
  positive("sac.batch_size", c.sac.batch_size);
  at_most("sac.batch_size", c.sac.batch_size, kMaxBatchSize);
  positive("sac.critic_interval", c.sac.critic_interval);
  positive("sac.actor_interval", c.sac.actor_interval);
  unit_interval("sac.gamma", c.sac.gamma);
  unit_interval("sac.polyak", c.sac.polyak);
  if (c.sac.critic_warmup < 0) field_error("sac.critic_warmup", "must not be negative");
  if (c.sac.actor_warmup < 0) field_error("sac.actor_warmup", "must not be negative");
  positive("sac.initial_temperature", c.sac.initial_temperature);
  if (!(c.sac.log_std_min < c.sac.log_std_max) || c.sac.log_std_min < -20 || c.sac.log_std_max > 5)
    field_error("sac.log_std_min", "with sac.log_std_max must make -20 <= min < max <= 5, got " + std::to_string(c.sac.log_std_min) +
                                " and " + std::to_string(c.sac.log_std_max));
  // The header applies one activation to every layer, and SAC's actions are squashed by
  // tanh: its deployed mean is exact only with tanh in the hidden layers too.
  if (c.algorithm == Algorithm::sac && c.activation != nn::Activation::tanh)
    field_error("activation", "must be \"tanh\" for SAC, whose actions are tanh-squashed: the firmware header applies one "
                       "activation to every layer");
}

extern const char kTrackingConfigText[];

TrainingConfig tracking_training_config() { return training_config_from_json(parse_json(std::string(kTrackingConfigText))); }

TrainingConfig load_training_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot open config file " + path);
  try {
    return training_config_from_json(parse_json(in));
  } catch (const json::exception& e) {
    throw ConfigError("config file " + path + " is not valid JSON: " + e.what());
  }
}

}  // namespace rotorlab
