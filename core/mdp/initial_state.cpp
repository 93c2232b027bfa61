#include "core/mdp/initial_state.hpp"

#include <algorithm>
#include <cmath>

namespace rotorlab {
namespace {

// Uniform on SO(3) (Shoemake's subgroup algorithm), rejected until the rotation angle
// 2 acos(|q_w|) is within the bound.
std::array<float, 4> sample_orientation(float max_angle, Rng& rng) {
  const float min_abs_w = std::cos(max_angle / 2);
  for (;;) {
    const float u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
    const float a = std::sqrt(1 - u1), b = std::sqrt(u1);
    const float t2 = 6.28318531f * u2, t3 = 6.28318531f * u3;
    const std::array<float, 4> q = {b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)};
    if (std::abs(q[0]) >= min_abs_w) return q;
  }
}

float sample_disturbance(DisturbanceDistribution distribution, float scale, Rng& rng) {
  return distribution == DisturbanceDistribution::normal ? scale * rng.normal() : rng.uniform(-scale, scale);
}

}  // namespace

EpisodeStart sample_episode_start(const QuadrotorModel& model, const MdpConfig& c, Rng& rng) {
  EpisodeStart start;
  auto& s = start.state;
  if (rng.uniform() < c.guidance) {
    s.set(s.position(), {0, 0, 0});
    s.set(s.orientation(), {1, 0, 0, 0});
  } else {
    for (int i = 0; i < 3; ++i) s.position()[i] = rng.uniform(-c.initial_position, c.initial_position);
    const std::array<float, 4> q = sample_orientation(c.initial_max_angle, rng);
    s.set(s.orientation(), {q[0], q[1], q[2], q[3]});
  }
  for (int i = 0; i < 3; ++i) s.linear_velocity()[i] = rng.uniform(-c.initial_linear_velocity, c.initial_linear_velocity);
  for (int i = 0; i < 3; ++i)
    s.angular_velocity()[i] = rng.uniform(-c.initial_angular_velocity, c.initial_angular_velocity);
  for (int i = 0; i < 4; ++i) s.rpm()[i] = static_cast<float>(model.rpm_setpoint(0.0));

  const float weight = static_cast<float>(model.mass * model.gravity.norm());
  const float push[3] = {c.steady_push.x, c.steady_push.y, c.steady_push.z};
  for (int i = 0; i < 3; ++i) {
    start.disturbance.force[i] =
        c.disturbances ? sample_disturbance(c.disturbance_distribution, weight * c.disturbance_force, rng) : 0.0f;
    start.disturbance.force[i] += weight * push[i];
    start.disturbance.torque[i] =
        c.disturbances ? sample_disturbance(c.disturbance_distribution, weight * c.disturbance_torque, rng) : 0.0f;
  }
  if (c.random_observation_delay) {
    const auto upto = [&](int most) { return std::min(static_cast<int>(rng.uniform() * static_cast<float>(most + 1)), most); };
    start.delay = ObservationDelay{upto(c.observation_delay), upto(c.position_velocity_delay)};
  }
  return start;
}

int sample_episode_steps(const MdpConfig& c, Rng& rng) {
  if (c.short_episode_steps <= 0) return c.episode_steps;
  return rng.uniform() < c.full_episode_fraction ? c.episode_steps : std::min(c.short_episode_steps, c.episode_steps);
}

}  // namespace rotorlab
