#pragma once
// The paper's MDP as one plain configuration struct (reference §2 and §4). Defaults are
// rotorlab's recipe, which differs from the paper's baseline (MdpConfig::paper()) in the
// reward, the termination, short episodes, integral action and what a real drone adds
// (a late state estimate, larger pushes); each ablation of the paper is one switch here.
#include <cmath>
#include <cstdint>

#include "core/mdp/reward_config.hpp"

namespace rotorlab {

enum class DisturbanceDistribution { normal, uniform };

// Domain randomisation: per episode, each parameter of the model is multiplied by its own
// factor drawn uniformly from [1 - spread, 1 + spread] (inertia: one factor per axis;
// thrust curve: all coefficients; rotor positions: all arms together). Spreads 0: the
// exact model. With `privileged`, the critic sees the drawn factors (the actor never does).
struct RandomisationConfig {
  float mass = 0, inertia = 0, thrust_curve = 0, torque_constant = 0, motor_time_constant = 0, rotor_position = 0;
  bool privileged = true;
  bool any() const {
    return mass > 0 || inertia > 0 || thrust_curve > 0 || torque_constant > 0 || motor_time_constant > 0 ||
           rotor_position > 0;
  }
};
// Factors drawn per episode: mass, inertia x, y, z, thrust curve, torque constant, motor
// time constant, rotor positions.
constexpr int kRandomisedFactors = 8;

// A force on the airframe for the whole episode, on top of the drawn disturbance: a
// fraction of the weight m |g| per world axis (a steady wind, a push from the side).
struct SteadyPush {
  float x = 0, y = 0, z = 0;
};

// The most control steps an observation may arrive late.
constexpr int kMaxObservationDelay = 16;

// How many control steps late an episode's actor sees its state part and, on top, its
// position and linear velocity (MdpConfig::observation_delay, position_velocity_delay).
struct ObservationDelay {
  int state = 0, position_velocity = 0;
  int largest() const { return state > position_velocity ? state : position_velocity; }
};

struct MdpConfig {
  // Ablation switches (reference §4).
  bool observation_noise = true;
  bool disturbances = true;
  bool asymmetric_critic = true;   // false: the critic sees the actor's observation
  int action_history = 32;         // N_H, 0 allowed
  bool curriculum = true;          // false: target reward weights from the start
  bool rotor_delay = true;         // false: rotor speed = setpoint instantly, no rotor state
  // The paper's other two ablations are the training's, not the MDP's:
  // TrainingConfig::reward_recalculation and Td3Config::exploration_noise_decay.

  // Initial-state distribution.
  float guidance = 0.1f;                // probability of starting level at the origin
  float initial_position = 0.2f;        // m, uniform per axis
  float initial_max_angle = 1.5707964f; // rad, rotation angle bound (90 deg)
  float initial_linear_velocity = 1.0f; // m/s, uniform per axis
  float initial_angular_velocity = 1.0f;// rad/s, uniform per axis

  // Actor observation noise, standard deviations.
  float noise_position = 0.001f;
  float noise_orientation = 0.001f;
  float noise_linear_velocity = 0.002f;
  float noise_angular_velocity = 0.002f;

  // Per-episode disturbances, as fractions of the weight m |g|: force std in N and
  // torque std in N m (the sheet's alternative draws uniformly within the same bounds).
  // The recipe's force, half again the paper's 1/20, is what holds a policy against the
  // readiness suite's steady side push (docs/results.md, "Flight readiness").
  DisturbanceDistribution disturbance_distribution = DisturbanceDistribution::normal;
  float disturbance_force = 0.075f;
  float disturbance_torque = 1.0f / 10000.0f;

  // A real drone's state estimate arrives late (external positioning, the estimator's own
  // lag): the actor sees its state part (p + s, R, v, w) observation_delay control steps
  // late, and its position and linear velocity position_velocity_delay steps late, the
  // larger of the two for each entry. The action history is the controller's own memory,
  // never late. Until an episode has run that long, the first observation stands in.
  // The recipe trains with a state up to 2 steps late and a position and velocity up to
  // 5 (below): a policy trained on time falls when its state comes two steps late
  // (docs/results.md, "Flight readiness"); the paper trains on time.
  int observation_delay = 2;
  int position_velocity_delay = 5;
  // A real estimator's lag is not one number: with this, each episode draws its delays
  // uniformly from 0 up to the two above, so one policy learns to fly them all (the
  // action history shows how late its own commands come back).
  bool random_observation_delay = true;
  ObservationDelay fixed_observation_delay() const { return {observation_delay, position_velocity_delay}; }
  // The rotor speed fraction a command gets at episode step `step` (thrust_sag).
  float sag_speed(int step) const {
    const float t = step < episode_steps ? static_cast<float>(step) / static_cast<float>(episode_steps) : 1.0f;
    return std::sqrt(1.0f - thrust_sag * t);
  }
  int largest_observation_delay() const { return fixed_observation_delay().largest(); }
  SteadyPush steady_push;
  // A sagging battery: the thrust a command gives falls linearly over the episode, to
  // 1 - thrust_sag of its value at the last step (the rotor speed by the square root, as
  // thrust goes with the speed squared). 0: a battery that holds.
  float thrust_sag = 0;

  // Termination and truncation.
  float position_limit = 0.6f;
  float linear_velocity_limit = 2.0f;  // the paper: 1000 (off); see paper()
  float angular_velocity_limit = 1000.0f;
  int episode_steps = 500;
  // Short training episodes: with probability 1 - full_episode_fraction an episode is cut
  // (truncated: the critic bootstraps what follows) after short_episode_steps. A 300k-step
  // run of 5 s episodes holds only ~600 starts and as many disturbance draws, so recoveries
  // from hard starts stay rare; cut to 0.25 s it holds thousands. The few full episodes keep
  // the long hover (the integral wound up, a history of the policy's own actions) in the
  // data: without them the policy settles tens of cm low. 0: every episode runs
  // episode_steps (the paper). Episodes from an explicit start always run in full.
  int short_episode_steps = 25;
  float full_episode_fraction = 0.03f;

  RewardConfig reward;  // reward_config.hpp

  // Integral action (position_integral.hpp): the policy sees p + s, s = k_i * integral of
  // p, |s| <= limit per axis. Gain in 1/s, limit in m; gain 0: off (the paper). 0.25/s
  // nulls a steady offset within seconds and stays slow against the policy's own loop.
  // The bound leaves room for the offset a settled policy of the late state holds under
  // its own bias: at 0.3 m such policies sat pinned at it, centimetres low.
  float position_integral_gain = 0.25f;
  float position_integral_limit = 0.6f;
  bool position_integral() const { return position_integral_gain != 0; }

  RandomisationConfig randomisation;

  int actor_observation_dim() const { return 18 + 4 * action_history; }
  // The privileged values: the actor's 18 state values noise-free, disturbance force
  // and torque, (with rotor delay) the normalised rotor speeds (the paper's 28), (with
  // integral action) the shift s, part of the state the critic must see, and the
  // model's randomised factors when the critic sees them.
  int privileged_observation_dim() const {
    return 18 + 6 + (rotor_delay ? 4 : 0) + (position_integral() ? 3 : 0) +
           (critic_sees_model() ? kRandomisedFactors : 0);
  }
  bool critic_sees_model() const { return randomisation.any() && randomisation.privileged; }
  // What the critic sees (observation.hpp, write_critic_observation): the privileged
  // values with the asymmetric critic, else the actor's own observation.
  int critic_observation_dim() const {
    return asymmetric_critic ? privileged_observation_dim() : actor_observation_dim();
  }
  static constexpr int action_dim() { return 4; }

  // The paper's MDP (reference §2), where rotorlab's recipe above differs from it. The
  // recipe trains mostly on short episodes (above), and ends an episode at 2 m/s: without that a drone that has lost control falls to
  // the box's edge collecting the alive bonus, and policies learn to hover high. Its
  // reward pulls towards the setpoint with |p| and, with a larger alive bonus, stays
  // positive over the starts (falling out early never pays). Its integral action removes
  // the offset a policy of p alone settles at under a steady disturbance or its own bias.
  static MdpConfig paper() {
    MdpConfig c;
    c.linear_velocity_limit = 1000.0f;
    c.reward.constant = 2.0f;
    c.reward.position_norm_weight = 0.0f;
    c.position_integral_gain = 0.0f;
    c.reward.action_baseline = {false, 0.334f};
    c.short_episode_steps = 0;  // every episode runs episode_steps
    c.full_episode_fraction = 1.0f;
    c.disturbance_force = 1.0f / 20.0f;
    c.observation_delay = 0;  // the state on time
    c.position_velocity_delay = 0;
    c.random_observation_delay = false;
    c.position_integral_limit = 0.3f;  // unused without integral action; the file's value
    c.reward.weights.factor.position = 1.2f;
    return c;
  }
};

// `c` with the state on time: the late state a recipe trains with is the real drone's, not
// the model's, so flights that compare with the model step for step (tracking, the
// firmware's software-in-the-loop test) see it on time unless they make it late.
inline MdpConfig with_state_on_time(MdpConfig c) {
  c.observation_delay = 0;
  c.position_velocity_delay = 0;
  c.random_observation_delay = false;
  return c;
}

// `trained` flown under the paper's conditions: its initial distribution, observation
// noise, disturbances, rotor delay, position box, no velocity limit and the exact model
// (no randomisation; `rotorlab eval --perturb` flies perturbed ones); the policy's
// observation and the reward stay `trained`'s. Every policy is judged under these, so
// numbers compare with the paper's whatever the recipe trained with.
inline MdpConfig under_paper_conditions(const MdpConfig& trained) {
  const MdpConfig p = MdpConfig::paper();
  MdpConfig c = trained;
  c.observation_noise = p.observation_noise;
  c.disturbances = p.disturbances;
  c.rotor_delay = p.rotor_delay;
  c.guidance = p.guidance;
  c.initial_position = p.initial_position;
  c.initial_max_angle = p.initial_max_angle;
  c.initial_linear_velocity = p.initial_linear_velocity;
  c.initial_angular_velocity = p.initial_angular_velocity;
  c.noise_position = p.noise_position;
  c.noise_orientation = p.noise_orientation;
  c.noise_linear_velocity = p.noise_linear_velocity;
  c.noise_angular_velocity = p.noise_angular_velocity;
  c.disturbance_distribution = p.disturbance_distribution;
  c.disturbance_force = p.disturbance_force;
  c.disturbance_torque = p.disturbance_torque;
  c.observation_delay = p.observation_delay;
  c.position_velocity_delay = p.position_velocity_delay;
  c.random_observation_delay = p.random_observation_delay;
  c.steady_push = p.steady_push;
  c.thrust_sag = p.thrust_sag;
  c.position_limit = p.position_limit;
  c.linear_velocity_limit = p.linear_velocity_limit;
  c.angular_velocity_limit = p.angular_velocity_limit;
  c.episode_steps = p.episode_steps;
  c.short_episode_steps = p.short_episode_steps;
  c.full_episode_fraction = p.full_episode_fraction;
  // The critic's input is not flown, so only the draws go: what the actor sees stays.
  c.randomisation = RandomisationConfig{};
  return c;
}

}  // namespace rotorlab
