#include "core/rl/training_config.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "core/sim/model_presets.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {
namespace {

using nlohmann::json;

// The largest reward scale or constant (in magnitude) a configuration may give.
constexpr double kMaxRewardTerm = 1e6;

// One list of (name, member) per struct serves writing and reading.
template <class V>
void visit(RewardWeights& w, V&& v) {
  v("position", w.position);
  v("orientation", w.orientation);
  v("linear_velocity", w.linear_velocity);
  v("angular_velocity", w.angular_velocity);
  v("action", w.action);
}

template <class V>
void visit(CurriculumConfig& c, V&& v) {
  v("initial", c.initial);
  v("target", c.target);
  v("factor", c.factor);
  v("interval", c.interval);
}

template <class V>
void visit(RewardConfig& c, V&& v) {
  v("scale", c.scale);
  v("constant", c.constant);
  v("action_baseline", c.action_baseline);
  v("position_norm_weight", c.position_norm_weight);
  v("weights", c.weights);
}

template <class V>
void visit(RandomisationConfig& c, V&& v) {
  v("mass", c.mass);
  v("inertia", c.inertia);
  v("thrust_curve", c.thrust_curve);
  v("torque_constant", c.torque_constant);
  v("motor_time_constant", c.motor_time_constant);
  v("rotor_position", c.rotor_position);
  v("privileged", c.privileged);
}

template <class V>
void visit(MdpConfig& c, V&& v) {
  v("observation_noise", c.observation_noise);
  v("disturbances", c.disturbances);
  v("asymmetric_critic", c.asymmetric_critic);
  v("action_history", c.action_history);
  v("curriculum", c.curriculum);
  v("rotor_delay", c.rotor_delay);
  v("guidance", c.guidance);
  v("initial_position", c.initial_position);
  v("initial_max_angle", c.initial_max_angle);
  v("initial_linear_velocity", c.initial_linear_velocity);
  v("initial_angular_velocity", c.initial_angular_velocity);
  v("noise_position", c.noise_position);
  v("noise_orientation", c.noise_orientation);
  v("noise_linear_velocity", c.noise_linear_velocity);
  v("noise_angular_velocity", c.noise_angular_velocity);
  v("disturbance_distribution", c.disturbance_distribution);
  v("disturbance_force", c.disturbance_force);
  v("disturbance_torque", c.disturbance_torque);
  v("position_limit", c.position_limit);
  v("linear_velocity_limit", c.linear_velocity_limit);
  v("angular_velocity_limit", c.angular_velocity_limit);
  v("episode_steps", c.episode_steps);
  v("short_episode_steps", c.short_episode_steps);
  v("full_episode_fraction", c.full_episode_fraction);
  v("reward", c.reward);
  v("randomisation", c.randomisation);
  v("position_integral_gain", c.position_integral_gain);
  v("position_integral_limit", c.position_integral_limit);
}

template <class V>
void visit(nn::AdamConfig& c, V&& v) {
  v("learning_rate", c.learning_rate);
  v("beta1", c.beta1);
  v("beta2", c.beta2);
  v("epsilon", c.epsilon);
  v("weight_decay", c.weight_decay);
}

// The run-wide settings, every algorithm's, at the top level of the JSON.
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
void visit(SacConfig& c, V&& v) {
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
void visit(Td3Config& c, V&& v) {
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
  v("critic_warmup", c.critic_warmup);
  v("actor_warmup", c.actor_warmup);
  v("shared_critic_batch", c.shared_critic_batch);
  v("deploy_polyak_actor", c.deploy_polyak_actor);
}

// The structs that have a field list above (and become nested JSON objects).
template <class T>
struct is_struct
    : std::bool_constant<std::is_same_v<T, RewardWeights> || std::is_same_v<T, CurriculumConfig> || std::is_same_v<T, RewardConfig> ||
                         std::is_same_v<T, MdpConfig> || std::is_same_v<T, RandomisationConfig> || std::is_same_v<T, nn::AdamConfig> ||
                         std::is_same_v<T, Td3Config> || std::is_same_v<T, SacConfig>> {};

const char* name_of(Algorithm a) { return a == Algorithm::sac ? "sac" : "td3"; }
const char* name_of(DisturbanceDistribution d) { return d == DisturbanceDistribution::normal ? "normal" : "uniform"; }
const char* name_of(nn::Activation a) {
  return a == nn::Activation::fast_tanh ? "fast_tanh" : a == nn::Activation::tanh ? "tanh" : "identity";
}

struct Writer {
  json& out;
  template <class T>
  void operator()(const char* name, T& value) {
    if constexpr (is_struct<T>::value) {
      json nested = json::object();
      visit(value, Writer{nested});
      out[name] = nested;
    } else if constexpr (std::is_enum_v<T>) {
      out[name] = name_of(value);
    } else if constexpr (std::is_same_v<T, ActionBaseline>) {
      out[name] = value.hover ? json("hover") : json(value.value);
    } else {
      out[name] = value;
    }
  }
};

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw ConfigError("config field \"" + field + "\": " + what, field);
}

struct Reader {
  const json& in;
  std::string where;

  static void check_known(const json& in, const std::string& where, const std::set<std::string>& known) {
    if (!in.is_object()) fail(where, "must be an object, got " + in.dump());
    for (const auto& [key, value] : in.items())
      if (!known.count(key)) fail(where.empty() ? key : where + "." + key, "unknown field");
  }

  template <class S>
  static void read(const json& in, const std::string& where, S& s) {
    std::set<std::string> known;
    visit(s, [&](const char* name, auto&) { known.insert(name); });
    check_known(in, where, known);
    visit(s, Reader{in, where});
  }

  template <class T>
  void operator()(const char* name, T& value) {
    if (!in.contains(name)) return;
    const json& v = in.at(name);
    const std::string field = where.empty() ? name : where + "." + name;
    if constexpr (is_struct<T>::value) {
      read(v, field, value);
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) fail(field, "must be true or false, got " + v.dump());
      value = v.get<bool>();
    } else if constexpr (std::is_same_v<T, ActionBaseline>) {
      if (v == "hover") {
        value = {true, 0.0f};
      } else {
        float x = 0;
        (*this)(name, x);  // the number checks below
        value = {false, x};
      }
    } else if constexpr (std::is_same_v<T, DisturbanceDistribution>) {
      if (v == "normal") value = DisturbanceDistribution::normal;
      else if (v == "uniform") value = DisturbanceDistribution::uniform;
      else fail(field, "must be \"normal\" or \"uniform\", got " + v.dump());
    } else if constexpr (std::is_same_v<T, Algorithm>) {
      if (v == "td3") value = Algorithm::td3;
      else if (v == "sac") value = Algorithm::sac;
      else fail(field, "must be \"td3\" or \"sac\", got " + v.dump());
    } else if constexpr (std::is_same_v<T, nn::Activation>) {
      if (v == "fast_tanh") value = nn::Activation::fast_tanh;
      else if (v == "tanh") value = nn::Activation::tanh;
      else fail(field, "must be \"fast_tanh\" or \"tanh\", got " + v.dump());
    } else if constexpr (std::is_integral_v<T>) {
      if (!v.is_number_integer()) fail(field, "must be an integer, got " + v.dump());
      // Checked before the conversion, which would wrap silently.
      const bool fits = v.is_number_unsigned() ? v.get<uint64_t>() <= uint64_t(std::numeric_limits<T>::max())
                                               : v.get<int64_t>() >= int64_t(std::numeric_limits<T>::min()) &&
                                                     (std::is_unsigned_v<T> || v.get<int64_t>() <= int64_t(std::numeric_limits<T>::max()));
      if (!fits) fail(field, "must be an integer from " + std::to_string(std::numeric_limits<T>::min()) + " to " +
                                 std::to_string(std::numeric_limits<T>::max()) + ", got " + v.dump());
      value = v.get<T>();
    } else {
      if (!v.is_number()) fail(field, "must be a number, got " + v.dump());
      const double x = v.get<double>();
      if (!std::isfinite(x)) fail(field, "must be finite, got " + v.dump());
      // Training computes in float: a larger value would become infinity there.
      if (std::abs(x) > FLT_MAX) fail(field, "must be at most 3.4e38 in magnitude (a float), got " + v.dump());
      value = static_cast<T>(x);
    }
  }
};

const char* const kRunSettings[] = {"algorithm", "total_steps", "hidden_units", "activation", "threads",
                                    "reward_recalculation"};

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
    if (j.contains(to)) fail(dotted(from), "is \"" + dotted(to) + "\" now, which the file gives too; keep that one");
    json value = j[from];
    if (from.back() == "parallel_critics") {
      if (!value.is_boolean()) fail(dotted(from), "must be true or false, got " + value.dump());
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
    for (const char* added : {"position_integral_gain", "short_episode_steps"})
      if (!filled["mdp"].contains(added)) filled["mdp"][added] = 0;
    json& reward = filled["mdp"]["reward"];
    if (reward.is_null()) reward = json::object();
    if (reward.is_object() && !reward.contains("position_norm_weight")) reward["position_norm_weight"] = 0;
  }
  return training_config_from_json(filled);
}

json training_config_to_json(const TrainingConfig& config) {
  TrainingConfig c = config;
  json out = json::object(), mdp = json::object(), td3 = json::object(), sac = json::object();
  visit_run_settings(c, Writer{out});
  visit(c.mdp, Writer{mdp});
  visit(c.td3, Writer{td3});
  visit(c.sac, Writer{sac});
  out["seed"] = c.seed;
  out["model"] = model_to_json(c.model);
  out["mdp"] = mdp;
  out["td3"] = td3;
  out["sac"] = sac;
  return out;
}

TrainingConfig training_config_from_json(const json& file) {
  TrainingConfig c;
  std::set<std::string> known = {"seed", "model", "mdp", "td3", "sac"};
  known.insert(std::begin(kRunSettings), std::end(kRunSettings));
  Reader::check_known(file, "", known);
  const json j = in_current_layout(file);
  visit_run_settings(c, Reader{j, ""});
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) fail("seed", "must be a non-negative integer, got " + j["seed"].dump());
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
  if (j.contains("mdp")) Reader::read(j["mdp"], "mdp", c.mdp);
  if (j.contains("td3")) Reader::read(j["td3"], "td3", c.td3);
  if (j.contains("sac")) Reader::read(j["sac"], "sac", c.sac);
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
    if (!(x > 0)) fail(field, "must be positive, got " + std::to_string(x));
  };
  const auto non_negative = [](const char* field, double x) {
    if (!(x >= 0)) fail(field, "must not be negative, got " + std::to_string(x));
  };
  const auto unit_interval = [](const char* field, double x) {
    if (!(x >= 0 && x <= 1)) fail(field, "must be in [0, 1], got " + std::to_string(x));
  };
  // Sizes are bounded so that a typo fails here, naming the field, instead of in an
  // allocation of the networks or the replay buffer.
  const auto at_most = [](const char* field, double x, double limit) {
    if (x > limit) fail(field, "must be at most " + std::to_string(static_cast<int64_t>(limit)) + ", got " + std::to_string(static_cast<int64_t>(x)));
  };
  if (c.mdp.action_history < 0 || c.mdp.action_history > 1000)
    fail("mdp.action_history", "must be in [0, 1000], got " + std::to_string(c.mdp.action_history));
  // The returns and critic targets sum rewards in float over ~1 / (1 - gamma) steps: a
  // scale or constant beyond this overflows them and the training then blames the learning rate.
  const auto reward_term = [](const char* field, double x, double lo) {
    if (!(x >= lo && x <= kMaxRewardTerm))
      fail(field, "must be from " + std::to_string(static_cast<int64_t>(lo)) + " to " +
                      std::to_string(static_cast<int64_t>(kMaxRewardTerm)) + ", got " + std::to_string(x));
  };
  reward_term("mdp.reward.scale", c.mdp.reward.scale, 0);
  reward_term("mdp.reward.constant", c.mdp.reward.constant, -kMaxRewardTerm);
  positive("mdp.episode_steps", c.mdp.episode_steps);
  non_negative("mdp.short_episode_steps", c.mdp.short_episode_steps);
  unit_interval("mdp.full_episode_fraction", c.mdp.full_episode_fraction);
  positive("mdp.position_limit", c.mdp.position_limit);
  positive("mdp.linear_velocity_limit", c.mdp.linear_velocity_limit);
  positive("mdp.angular_velocity_limit", c.mdp.angular_velocity_limit);
  positive("mdp.reward.weights.interval", static_cast<double>(c.mdp.reward.weights.interval));
  unit_interval("mdp.guidance", c.mdp.guidance);
  non_negative("mdp.initial_position", c.mdp.initial_position);
  non_negative("mdp.initial_max_angle", c.mdp.initial_max_angle);
  non_negative("mdp.initial_linear_velocity", c.mdp.initial_linear_velocity);
  non_negative("mdp.initial_angular_velocity", c.mdp.initial_angular_velocity);
  non_negative("mdp.noise_position", c.mdp.noise_position);
  non_negative("mdp.noise_orientation", c.mdp.noise_orientation);
  non_negative("mdp.noise_linear_velocity", c.mdp.noise_linear_velocity);
  non_negative("mdp.noise_angular_velocity", c.mdp.noise_angular_velocity);
  non_negative("mdp.disturbance_force", c.mdp.disturbance_force);
  non_negative("mdp.disturbance_torque", c.mdp.disturbance_torque);
  non_negative("mdp.reward.position_norm_weight", c.mdp.reward.position_norm_weight);
  non_negative("mdp.position_integral_gain", c.mdp.position_integral_gain);
  positive("mdp.position_integral_limit", c.mdp.position_integral_limit);
  // A factor 1 - spread must stay positive: mass, inertia and time constant must.
  const RandomisationConfig& r = c.mdp.randomisation;
  for (const auto& [field, spread] : {std::pair<const char*, float>{"mdp.randomisation.mass", r.mass},
                                      {"mdp.randomisation.inertia", r.inertia},
                                      {"mdp.randomisation.thrust_curve", r.thrust_curve},
                                      {"mdp.randomisation.torque_constant", r.torque_constant},
                                      {"mdp.randomisation.motor_time_constant", r.motor_time_constant},
                                      {"mdp.randomisation.rotor_position", r.rotor_position}})
    if (!(spread >= 0 && spread < 1)) fail(field, "must be a relative spread in [0, 1), got " + std::to_string(spread));
  positive("hidden_units", c.hidden_units);
  at_most("hidden_units", c.hidden_units, kMaxHiddenUnits);
  if (c.threads != 1 && c.threads != 2) fail("threads", "must be 1 or 2, got " + std::to_string(c.threads));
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
  for (const auto& [name, o] : {std::pair<std::string, const nn::AdamConfig&>{"td3.actor_optimizer", c.td3.actor_optimizer},
                                {"td3.critic_optimizer", c.td3.critic_optimizer},
                                {"sac.actor_optimizer", c.sac.actor_optimizer},
                                {"sac.critic_optimizer", c.sac.critic_optimizer},
                                {"sac.temperature_optimizer", c.sac.temperature_optimizer}}) {
    positive((name + ".learning_rate").c_str(), o.learning_rate);
    positive((name + ".epsilon").c_str(), o.epsilon);
    if (!(o.beta1 >= 0 && o.beta1 < 1)) fail(name + ".beta1", "must be in [0, 1), got " + std::to_string(o.beta1));
    if (!(o.beta2 >= 0 && o.beta2 < 1)) fail(name + ".beta2", "must be in [0, 1), got " + std::to_string(o.beta2));
    non_negative((name + ".weight_decay").c_str(), o.weight_decay);
  }
  unit_interval("td3.gamma", c.td3.gamma);
  unit_interval("td3.polyak", c.td3.polyak);
  if (c.td3.critic_warmup < 0) fail("td3.critic_warmup", "must not be negative");
  if (c.td3.actor_warmup < 0) fail("td3.actor_warmup", "must not be negative");
  positive("sac.batch_size", c.sac.batch_size);
  at_most("sac.batch_size", c.sac.batch_size, kMaxBatchSize);
  positive("sac.critic_interval", c.sac.critic_interval);
  positive("sac.actor_interval", c.sac.actor_interval);
  unit_interval("sac.gamma", c.sac.gamma);
  unit_interval("sac.polyak", c.sac.polyak);
  if (c.sac.critic_warmup < 0) fail("sac.critic_warmup", "must not be negative");
  if (c.sac.actor_warmup < 0) fail("sac.actor_warmup", "must not be negative");
  positive("sac.initial_temperature", c.sac.initial_temperature);
  if (!(c.sac.log_std_min < c.sac.log_std_max) || c.sac.log_std_min < -20 || c.sac.log_std_max > 5)
    fail("sac.log_std_min", "with sac.log_std_max must make -20 <= min < max <= 5, got " + std::to_string(c.sac.log_std_min) +
                                " and " + std::to_string(c.sac.log_std_max));
  // The header applies one activation to every layer, and SAC's actions are squashed by
  // tanh: its deployed mean is exact only with tanh in the hidden layers too.
  if (c.algorithm == Algorithm::sac && c.activation != nn::Activation::tanh)
    fail("activation", "must be \"tanh\" for SAC, whose actions are tanh-squashed: the firmware header applies one "
                       "activation to every layer");
}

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
