#include "core/mdp/mdp_config_json.hpp"

#include <cmath>

#include "core/util/json_fields.hpp"

namespace rotorlab {

using nlohmann::json;

namespace {
// The largest reward scale or constant (in magnitude) a configuration may give.
constexpr double kMaxRewardTerm = 1e6;
}  // namespace

template <class V>
void visit_fields(RewardWeights& w, V&& v) {
  v("position", w.position);
  v("orientation", w.orientation);
  v("linear_velocity", w.linear_velocity);
  v("angular_velocity", w.angular_velocity);
  v("action", w.action);
}

template <class V>
void visit_fields(CurriculumConfig& c, V&& v) {
  v("initial", c.initial);
  v("target", c.target);
  v("factor", c.factor);
  v("interval", c.interval);
}

template <class V>
void visit_fields(RewardConfig& c, V&& v) {
  v("scale", c.scale);
  v("constant", c.constant);
  v("action_baseline", c.action_baseline);
  v("position_norm_weight", c.position_norm_weight);
  v("weights", c.weights);
}

template <class V>
void visit_fields(RandomisationConfig& c, V&& v) {
  v("mass", c.mass);
  v("inertia", c.inertia);
  v("thrust_curve", c.thrust_curve);
  v("torque_constant", c.torque_constant);
  v("motor_time_constant", c.motor_time_constant);
  v("rotor_position", c.rotor_position);
  v("privileged", c.privileged);
}

template <class V>
void visit_fields(SteadyPush& p, V&& v) {
  v("x", p.x);
  v("y", p.y);
  v("z", p.z);
}

template <class V>
void visit_fields(MdpConfig& c, V&& v) {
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
  v("observation_delay", c.observation_delay);
  v("position_velocity_delay", c.position_velocity_delay);
  v("random_observation_delay", c.random_observation_delay);
  v("steady_push", c.steady_push);
  v("thrust_sag", c.thrust_sag);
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

json field_to_json(const DisturbanceDistribution& d) { return d == DisturbanceDistribution::normal ? "normal" : "uniform"; }
void field_from_json(const json& v, const std::string& field, DisturbanceDistribution& d) {
  if (v == "normal") d = DisturbanceDistribution::normal;
  else if (v == "uniform") d = DisturbanceDistribution::uniform;
  else field_error(field, "must be \"normal\" or \"uniform\", got " + v.dump());
}

// "hover" (the model's hover action) or a number.
json field_to_json(const ActionBaseline& b) { return b.hover ? json("hover") : json(b.value); }
void field_from_json(const json& v, const std::string& field, ActionBaseline& b) {
  if (v == "hover") {
    b = {true, 0.0f};
    return;
  }
  float x = 0;
  json_fields::read_number(v, field, x);
  b = {false, x};
}

json mdp_config_to_json(const MdpConfig& config) { return fields_to_json(config); }

void mdp_config_from_json(const json& in, const std::string& where, MdpConfig& config) { fields_from_json(in, where, config); }

void validate_mdp_config(const MdpConfig& c, const std::string& where) {
  if (c.action_history < 0 || c.action_history > 1000)
    field_error(where + ".action_history", "must be in [0, 1000], got " + std::to_string(c.action_history));
  // The returns and critic targets sum rewards in float over ~1 / (1 - gamma) steps: a
  // scale or constant beyond this overflows them and the training then blames the learning rate.
  const auto reward_term = [](const std::string& field, double x, double lo) {
    if (!(x >= lo && x <= kMaxRewardTerm))
      field_error(field, "must be from " + std::to_string(static_cast<int64_t>(lo)) + " to " +
                      std::to_string(static_cast<int64_t>(kMaxRewardTerm)) + ", got " + std::to_string(x));
  };
  reward_term(where + ".reward.scale", c.reward.scale, 0);
  reward_term(where + ".reward.constant", c.reward.constant, -kMaxRewardTerm);
  require_positive(where + ".episode_steps", c.episode_steps);
  require_non_negative(where + ".short_episode_steps", c.short_episode_steps);
  require_unit_interval(where + ".full_episode_fraction", c.full_episode_fraction);
  require_positive(where + ".position_limit", c.position_limit);
  require_positive(where + ".linear_velocity_limit", c.linear_velocity_limit);
  require_positive(where + ".angular_velocity_limit", c.angular_velocity_limit);
  require_positive(where + ".reward.weights.interval", static_cast<double>(c.reward.weights.interval));
  require_unit_interval(where + ".guidance", c.guidance);
  require_non_negative(where + ".initial_position", c.initial_position);
  require_non_negative(where + ".initial_max_angle", c.initial_max_angle);
  require_non_negative(where + ".initial_linear_velocity", c.initial_linear_velocity);
  require_non_negative(where + ".initial_angular_velocity", c.initial_angular_velocity);
  require_non_negative(where + ".noise_position", c.noise_position);
  require_non_negative(where + ".noise_orientation", c.noise_orientation);
  require_non_negative(where + ".noise_linear_velocity", c.noise_linear_velocity);
  require_non_negative(where + ".noise_angular_velocity", c.noise_angular_velocity);
  require_non_negative(where + ".disturbance_force", c.disturbance_force);
  require_non_negative(where + ".disturbance_torque", c.disturbance_torque);
  require_non_negative(where + ".reward.position_norm_weight", c.reward.position_norm_weight);
  require_non_negative(where + ".position_integral_gain", c.position_integral_gain);
  require_positive(where + ".position_integral_limit", c.position_integral_limit);
  // A factor 1 - spread must stay positive: mass, inertia and time constant must.
  for (const auto& [field, delay] : {std::pair<std::string, int>{where + ".observation_delay", c.observation_delay},
                                     {where + ".position_velocity_delay", c.position_velocity_delay}})
    if (delay < 0 || delay > kMaxObservationDelay)
      field_error(field, "must be from 0 to " + std::to_string(kMaxObservationDelay) + " control steps, got " +
                             std::to_string(delay));
  for (const auto& [field, push] : {std::pair<std::string, float>{where + ".steady_push.x", c.steady_push.x},
                                    {where + ".steady_push.y", c.steady_push.y},
                                    {where + ".steady_push.z", c.steady_push.z}})
    if (!(std::abs(push) <= 1)) field_error(field, "must be a fraction of the weight in [-1, 1], got " + std::to_string(push));
  if (!(c.thrust_sag >= 0 && c.thrust_sag <= 0.9))
    field_error(where + ".thrust_sag", "must be a fraction of the thrust in [0, 0.9], got " + std::to_string(c.thrust_sag));
  const RandomisationConfig& r = c.randomisation;
  for (const auto& [field, spread] : {std::pair<std::string, float>{where + ".randomisation.mass", r.mass},
                                      {where + ".randomisation.inertia", r.inertia},
                                      {where + ".randomisation.thrust_curve", r.thrust_curve},
                                      {where + ".randomisation.torque_constant", r.torque_constant},
                                      {where + ".randomisation.motor_time_constant", r.motor_time_constant},
                                      {where + ".randomisation.rotor_position", r.rotor_position}})
    if (!(spread >= 0 && spread < 1)) field_error(field, "must be a relative spread in [0, 1), got " + std::to_string(spread));
}

}  // namespace rotorlab
