#include "core/mdp/environment.hpp"

#include <algorithm>
#include <cstring>

#include "core/mdp/mdp_for_model.hpp"
#include "core/mdp/observation.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/mdp/reward.hpp"

namespace rotorlab {

Environment::Environment(const QuadrotorModel& model, const MdpConfig& config)
    : model_(model),
      config_(resolved_for_model(config, model)),
      spreads_(randomisation_spreads(config.randomisation)),
      episode_model_(model),
      constants_(model, config.rotor_delay),
      history_(static_cast<size_t>(2 * std::max(config.action_history, 1) * 4), 0.0f),
      delayed_(config.largest_observation_delay() > 0
                   ? static_cast<size_t>(config.largest_observation_delay() + 1) * kStateObservationDim
                   : 0,
               0.0f),
      delay_(config.fixed_observation_delay()) {
  for (int i = 0; i < kStateObservationDim; ++i) noise_std_[i] = observation_noise_std(config, i);
  factors_.fill(1.0f);
}

void Environment::reset(Rng& rng) {
  if (config_.randomisation.any()) {
    factors_ = draw_model_factors(spreads_, rng);
    apply_model_factors(model_, factors_, episode_model_);
    constants_ = DynamicsConstants<float>(episode_model_, config_.rotor_delay);
  }
  // The start (rotor speeds, disturbance scale) follows the episode's model.
  reset(sample_episode_start(episode_model_, config_, rng));
  episode_limit_ = sample_episode_steps(config_, rng);
}

void Environment::reset(const EpisodeStart& start) {
  state_ = start.state;
  disturbance_ = start.disturbance;
  delay_ = start.delay.value_or(config_.fixed_observation_delay());
  // The first observation is a control step too: its error is integrated before it is shown.
  std::fill(integral_shift_, integral_shift_ + 3, 0.0f);
  if (config_.position_integral())
    advance_position_integral(position_integral(config_, model_.dt), state_.position(), integral_shift_);
  steps_ = 0;
  episode_limit_ = config_.episode_steps;
  const float initial = static_cast<float>(model_.action_for_rpm(model_.rpm_setpoint(0.0)));
  std::fill(history_.begin(), history_.end(), initial);
  head_ = 0;
  // Nothing older than the start: it stands in for every late observation until then.
  if (!delayed_.empty()) {
    delayed_head_ = static_cast<int>(delayed_.size()) / kStateObservationDim - 1;
    record_state_observation();  // into slot 0
    for (size_t at = kStateObservationDim; at < delayed_.size(); at += kStateObservationDim)
      std::copy_n(delayed_.begin(), kStateObservationDim, delayed_.begin() + static_cast<std::ptrdiff_t>(at));
  }
}

void Environment::record_state_observation() {
  const int slots = static_cast<int>(delayed_.size()) / kStateObservationDim;
  delayed_head_ = delayed_head_ + 1 == slots ? 0 : delayed_head_ + 1;
  float* out = &delayed_[static_cast<size_t>(delayed_head_) * kStateObservationDim];
  write_state_observation(state_, out, 1);
  for (int i = 0; i < 3; ++i) out[i] += integral_shift_[i];
}

void Environment::push_history(const float action[4]) {
  const int n = config_.action_history;
  if (n == 0) return;
  head_ = head_ + 1 == n ? 0 : head_ + 1;
  std::memcpy(&history_[head_ * 4], action, 4 * sizeof(float));
  std::memcpy(&history_[(head_ + n) * 4], action, 4 * sizeof(float));
}

void Environment::observe(float* actor, float* critic, Rng& rng) const {
  if (delayed_.empty()) {
    write_state_observation(state_, actor, 1);
  } else {
    const int slots = static_cast<int>(delayed_.size()) / kStateObservationDim;
    for (int i = 0; i < kStateObservationDim; ++i) {
      const int slot = (delayed_head_ - observation_delay_of(delay_, i) + slots) % slots;
      actor[i] = delayed_[static_cast<size_t>(slot) * kStateObservationDim + i];
    }
  }
  if (config_.observation_noise) {
    float noise[kStateObservationDim];
    rng.fill_normal(noise, kStateObservationDim);
    for (int i = 0; i < kStateObservationDim; ++i) actor[i] += noise_std_[i] * noise[i];
  }
  // (A late observation holds the shift of its own instant already.)
  if (config_.position_integral() && delayed_.empty())
    for (int i = 0; i < 3; ++i) actor[i] += integral_shift_[i];
  const int n = config_.action_history;
  if (n > 0) std::memcpy(actor + kStateObservationDim, action_history(), static_cast<size_t>(n) * 4 * sizeof(float));
  if (!critic) return;
  float privileged[kPrivilegedObservationMaxDim];
  write_privileged(privileged);
  write_critic_observation(
      config_, privileged,
      [&](float* out) { std::memcpy(out, actor, static_cast<size_t>(actor_observation_dim()) * sizeof(float)); },
      critic);
}

void Environment::write_privileged(float* out) const {
  write_privileged_observation(state_, disturbance_, integral_shift_, config_, constants_.rpm_min, constants_.rpm_max,
                               out);
  if (config_.critic_sees_model())
    write_model_factors(spreads_, factors_, out + config_.privileged_observation_dim() - kRandomisedFactors);
}

StepResult Environment::step(const float action[4], const RewardWeights& weights) {
  float a[4];
  for (int i = 0; i < 4; ++i) a[i] = clamp_to(action[i], -1.0f, 1.0f);
  const auto& s = state_;
  const float r = reward(weights, config_, s.position(), s.orientation()[0] * s.orientation()[0],
                         s.linear_velocity(), s.angular_velocity(), a);
  if (config_.thrust_sag > 0)
    rk4_step(constants_, state_, a, disturbance_, config_.sag_speed(steps_));
  else
    rk4_step(constants_, state_, a, disturbance_);
  if (config_.position_integral())
    advance_position_integral(position_integral(config_, model_.dt), state_.position(), integral_shift_);
  push_history(a);
  if (!delayed_.empty()) record_state_observation();
  ++steps_;
  return {r, is_terminal(state_, config_), steps_ >= episode_limit_};
}

void Environment::for_each_state(const std::function<void(void*, size_t)>& visit) {
  visit(&state_, sizeof state_);
  visit(&disturbance_, sizeof disturbance_);
  visit(&steps_, sizeof steps_);
  visit(history_.data(), history_.size() * sizeof(float));
  visit(&head_, sizeof head_);
  // Only with integral action, short episodes or randomisation, so checkpoints of other runs keep their layout.
  if (config_.position_integral()) visit(integral_shift_, sizeof integral_shift_);
  if (config_.short_episode_steps > 0) visit(&episode_limit_, sizeof episode_limit_);
  if (!delayed_.empty()) {
    visit(delayed_.data(), delayed_.size() * sizeof(float));
    visit(&delayed_head_, sizeof delayed_head_);
  }
  if (config_.random_observation_delay) visit(&delay_, sizeof delay_);
  if (config_.randomisation.any()) {
    visit(factors_.data(), sizeof factors_);
    apply_model_factors(model_, factors_, episode_model_);  // after a load: the loaded draw
    constants_ = DynamicsConstants<float>(episode_model_, config_.rotor_delay);
  }
}

}  // namespace rotorlab
