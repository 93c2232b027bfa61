#include "core/mdp/batch_environment.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "core/mdp/mdp_for_model.hpp"
#include "core/mdp/observation.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/mdp/reward.hpp"
#include "core/sim/simd_pack.hpp"

namespace rotorlab {
namespace {

// The batch steps every environment with one model's constants: per-episode models are the
// single Environment's (training); evaluations fly the exact model, or perturbed ones each
// in its own batch (rotorlab eval --perturb).
const MdpConfig& checked_for_batch(const MdpConfig& c) {
  if (c.randomisation.any())
    throw std::invalid_argument(
        "mdp.randomisation: the batch environment flies one model; evaluate perturbed models with "
        "rotorlab eval --perturb");
  return c;
}

}  // namespace

BatchEnvironment::BatchEnvironment(const QuadrotorModel& model, const MdpConfig& config, int size, uint64_t seed,
                                   uint64_t stream)
    : model_(model),
      config_(checked_for_batch(resolved_for_model(config, model))),
      constants_(model, config.rotor_delay),
      size_(size),
      width_((size + 15) / 16 * 16),
      rng_(seed, stream),
      state_(static_cast<size_t>(QuadrotorState<float>::kSize) * width_, 0.0f),
      disturbance_(6 * static_cast<size_t>(width_), 0.0f),
      integral_(config.position_integral() ? 3 * static_cast<size_t>(width_) : 0, 0.0f),
      observation_(static_cast<size_t>(config.actor_observation_dim()) * width_, 0.0f),
      delayed_(static_cast<size_t>(config.largest_observation_delay() > 0 ? config.largest_observation_delay() + 1 : 0) *
                   kStateObservationDim * width_,
               0.0f),
      delays_(config.random_observation_delay ? width_ : 0),
      noise_(static_cast<size_t>(kStateObservationDim) * width_, 0.0f),
      worst_(3 * static_cast<size_t>(width_), 0.0f),
      reward_(width_, 0.0f),
      terminated_(width_, 0),
      truncated_(width_, 0),
      steps_(width_, 0),
      limit_(width_, config.episode_steps) {
  reset_all();
}

namespace {

// Column i of the structure-of-arrays storage (row stride w) as one state.
// Environments i .. i+15 of the structure-of-arrays storage (row stride w).
inline QuadrotorState<Pack> load_state(const float* x, int w, int i) {
  QuadrotorState<Pack> s;
  for (int k = 0; k < QuadrotorState<Pack>::kSize; ++k) s[k] = Pack::load(x + k * w + i);
  return s;
}

inline void store_state(float* x, int w, int i, const QuadrotorState<Pack>& s) {
  for (int k = 0; k < QuadrotorState<Pack>::kSize; ++k) s[k].store(x + k * w + i);
}

inline Disturbance<Pack> load_disturbance(const float* x, int w, int i) {
  Disturbance<Pack> d;
  for (int k = 0; k < 3; ++k) {
    d.force[k] = Pack::load(x + k * w + i);
    d.torque[k] = Pack::load(x + (3 + k) * w + i);
  }
  return d;
}

}  // namespace

void BatchEnvironment::reset(int env, const EpisodeStart& start) {
  for (int k = 0; k < QuadrotorState<float>::kSize; ++k) state_[k * width_ + env] = start.state[k];
  for (int k = 0; k < 3; ++k) {
    disturbance_[k * width_ + env] = start.disturbance.force[k];
    disturbance_[(3 + k) * width_ + env] = start.disturbance.torque[k];
  }
  steps_[env] = 0;
  limit_[env] = config_.episode_steps;
  if (!delays_.empty()) delays_[env] = start.delay.value_or(config_.fixed_observation_delay());
  // As Environment::reset: the start's error is integrated before the first observation.
  float shift[3] = {0, 0, 0};
  if (config_.position_integral()) {
    advance_position_integral(position_integral(config_, model_.dt), start.state.position(), shift);
    for (int k = 0; k < 3; ++k) integral_[k * width_ + env] = shift[k];
  }
  const float initial = static_cast<float>(model_.action_for_rpm(model_.rpm_setpoint(0.0)));
  for (int k = kStateObservationDim; k < actor_observation_dim(); ++k) observation_[k * width_ + env] = initial;
  float column[kStateObservationDim];
  write_state_observation(start.state, column, 1);
  if (!delayed_.empty()) {
    // Nothing older than the start: it stands in for every late observation until then.
    for (int k = 0; k < 3; ++k) column[k] += shift[k];
    const size_t slot_size = static_cast<size_t>(kStateObservationDim) * width_;
    for (size_t at = 0; at < delayed_.size(); at += slot_size)
      for (int k = 0; k < kStateObservationDim; ++k) delayed_[at + static_cast<size_t>(k) * width_ + env] = column[k];
  }
  for (int k = 0; k < kStateObservationDim; ++k)
    observation_[k * width_ + env] =
        column[k] + (config_.observation_noise ? observation_noise_std(config_, k) * rng_.normal() : 0.0f);
  if (config_.position_integral() && delayed_.empty())
    for (int k = 0; k < 3; ++k) observation_[k * width_ + env] += shift[k];
}

QuadrotorState<float> BatchEnvironment::state(int env) const {
  QuadrotorState<float> s;
  for (int k = 0; k < QuadrotorState<float>::kSize; ++k) s[k] = state_[k * width_ + env];
  return s;
}

void BatchEnvironment::reset_all() {
  for (int i = 0; i < width_; ++i) restart(i);  // padding lanes too: they must hold a valid state
}

void BatchEnvironment::restart(int env) {
  reset(env, sample_episode_start(model_, config_, rng_));
  limit_[env] = sample_episode_steps(config_, rng_);
}

void BatchEnvironment::step(const float* actions, const RewardWeights& weights) {
  start_step();
  step_lanes(actions, weights, 0, width_);
  finish_step();
}

void BatchEnvironment::start_step() {
  if (!delayed_.empty()) {
    const int slots = static_cast<int>(delayed_.size() / (static_cast<size_t>(kStateObservationDim) * width_));
    delayed_head_ = delayed_head_ + 1 == slots ? 0 : delayed_head_ + 1;
  }
  if (config_.observation_noise) rng_.fill_normal(noise_.data(), static_cast<int>(noise_.size()));
}

void BatchEnvironment::step_lanes(const float* actions, const RewardWeights& weights, int begin, int end) {
  const int w = width_;
  float* state = state_.data();
  const float* disturbance = disturbance_.data();
  float* obs = observation_.data();
  float* worst = worst_.data();
  const PositionIntegral integral = position_integral(config_, model_.dt);
  // Dynamics, reward and the state rows of the observation, 16 environments at a time.
  for (int i = begin; i < end; i += Pack::kWidth) {
    QuadrotorState<Pack> s = load_state(state, w, i);
    const Disturbance<Pack> d = load_disturbance(disturbance, w, i);
    Pack a[4];
    for (int k = 0; k < 4; ++k) a[k] = clamp_to(Pack::load(actions + k * w + i), Pack(-1), Pack(1));
    rotorlab::reward(weights, config_, s.position(), s.orientation()[0] * s.orientation()[0], s.linear_velocity(),
                     s.angular_velocity(), a)
        .store(&reward_[i]);
    if (config_.thrust_sag > 0) {
      float speed[Pack::kWidth];
      for (int j = 0; j < Pack::kWidth; ++j) speed[j] = config_.sag_speed(steps_[i + j]);
      rk4_step(constants_, s, a, d, Pack::load(speed));
    } else {
      rk4_step(constants_, s, a, d);
    }
    store_state(state, w, i, s);
    write_state_observation(s, obs + i, w);
    if (config_.position_integral()) {
      Pack shift[3];
      for (int k = 0; k < 3; ++k) shift[k] = Pack::load(&integral_[k * w + i]);
      advance_position_integral(integral, s.position(), shift);
      for (int k = 0; k < 3; ++k) shift[k].store(&integral_[k * w + i]);
    }
    // Largest |p|, |v|, |w| component for the termination test below; max() drops NaNs,
    // the added 0 * sum brings back a NaN or infinity in any component.
    const auto largest = [](const Pack* x) {
      return max(max(abs(x[0]), abs(x[1])), abs(x[2])) + Pack(0) * (x[0] + x[1] + x[2]);
    };
    largest(s.position()).store(worst + i);
    largest(s.linear_velocity()).store(worst + w + i);
    largest(s.angular_velocity()).store(worst + 2 * w + i);
  }
  // Termination (as is_terminal: NaN counts as out of bounds) and truncation.
  for (int i = begin; i < end; ++i) {
    terminated_[i] = !(worst[i] <= config_.position_limit) || !(worst[w + i] <= config_.linear_velocity_limit) ||
                     !(worst[2 * w + i] <= config_.angular_velocity_limit);
    steps_[i] += 1;
    truncated_[i] = steps_[i] >= limit_[i];
  }
  next_observation(actions, begin, end);
}

void BatchEnvironment::finish_step() {
  for (int i = 0; i < size_; ++i)
    if (terminated_[i] || truncated_[i]) restart(i);
}

void BatchEnvironment::next_observation(const float* actions, int begin, int end) {
  const int w = width_, n = end - begin;
  float* obs = observation_.data();
  // Action history: shift one slot towards "oldest" and append the clamped actions.
  const int slots = config_.action_history;
  if (slots > 0) {
    float* history = observation_.data() + static_cast<size_t>(kStateObservationDim) * w;
    for (int r = 0; r < 4 * (slots - 1); ++r)
      std::copy_n(history + static_cast<size_t>(r + 4) * w + begin, n, history + static_cast<size_t>(r) * w + begin);
    float* newest = history + static_cast<size_t>(4 * (slots - 1)) * w;
    for (int k = 0; k < 4; ++k)
      for (int i = begin; i < end; ++i) newest[k * w + i] = clamp_to(actions[k * w + i], -1.0f, 1.0f);
  }
  if (!delayed_.empty()) take_late_observation(begin, end);
  add_observation_noise(begin, end);
  // The policy sees the position shifted by the integral action (after the noise, as the
  // single environment does); a restarted environment's shift is zero. A late observation
  // holds the shift of its own instant already.
  if (config_.position_integral() && delayed_.empty())
    for (int k = 0; k < 3; ++k)
      for (int i = begin; i < end; ++i) obs[k * w + i] += integral_[k * w + i];
}

// This step's state rows (with the integral's shift) into the ring, and the rows of the
// instants each entry is late by into the observation.
void BatchEnvironment::take_late_observation(int begin, int end) {
  const int w = width_;
  const int slots = static_cast<int>(delayed_.size() / (static_cast<size_t>(kStateObservationDim) * w));
  const auto row = [&](int slot, int k) { return &delayed_[(static_cast<size_t>(slot) * kStateObservationDim + k) * w]; };
  float* obs = observation_.data();
  for (int k = 0; k < kStateObservationDim; ++k) {
    float* newest = row(delayed_head_, k);
    for (int i = begin; i < end; ++i)
      newest[i] = obs[k * w + i] + (k < 3 && !integral_.empty() ? integral_[k * w + i] : 0.0f);
    if (delays_.empty()) {
      const float* late = row((delayed_head_ - observation_delay_of(config_.fixed_observation_delay(), k) + slots) % slots, k);
      std::copy(late + begin, late + end, obs + static_cast<size_t>(k) * w + begin);
    } else {
      for (int i = begin; i < end; ++i) {
        obs[k * w + i] = row((delayed_head_ - observation_delay_of(delays_[i], k) + slots) % slots, k)[i];
      }
    }
  }
}

// The noise start_step drew.
void BatchEnvironment::add_observation_noise(int begin, int end) {
  if (!config_.observation_noise) return;
  const int w = width_;
  float* obs = observation_.data();
  const float* noise = noise_.data();
  for (int k = 0; k < kStateObservationDim; ++k) {
    const float std = observation_noise_std(config_, k);
    for (int i = begin; i < end; ++i) obs[k * w + i] += std * noise[k * w + i];
  }
}

}  // namespace rotorlab
