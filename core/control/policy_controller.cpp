#include "core/control/policy_controller.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rotorlab {

namespace {
constexpr double kTrainedVelocityRange = 2.0;  // m/s per axis, see training_clip
}

TrackingClip training_clip(const MdpConfig& mdp) { return {mdp.position_limit, kTrainedVelocityRange}; }

void write_tracking_offsets(float* observation, const TrajectoryPoint& reference, const TrackingClip& clip) {
  for (int i = 0; i < 3; ++i) {
    const double p = observation[i] - reference.position[i], v = observation[12 + i] - reference.velocity[i];
    observation[i] = static_cast<float>(std::clamp(p, -clip.position_m, clip.position_m));
    observation[12 + i] = static_cast<float>(std::clamp(v, -clip.velocity_m_s, clip.velocity_m_s));
  }
}

PolicyController::PolicyController(const nn::Mlp<float>& actor, int observation_dim, const TrackingClip& clip,
                                   const PositionIntegral& integral)
    : actor_(actor), clip_(clip), integral_(integral), input_(observation_dim, 1), workspace_(actor, 1) {
  if (actor.input_size() != observation_dim)
    throw std::invalid_argument("policy takes " + std::to_string(actor.input_size()) + " inputs, the observation has " +
                                std::to_string(observation_dim));
  if (!(clip.position_m > 0) || !(clip.velocity_m_s > 0))
    throw std::invalid_argument("tracking clip must be positive");
}

void write_tracking_input(const float* observation, int observation_dim, const TrajectoryPoint& reference,
                          const TrackingClip& clip, const PositionIntegral& integral, float shift[3], float* input,
                          bool integrate) {
  std::copy(observation, observation + observation_dim, input);
  float offset[3];
  for (int i = 0; i < 3; ++i) offset[i] = static_cast<float>(observation[i] - reference.position[i]);
  write_tracking_offsets(input, reference, clip);
  if (integral.on()) {
    if (integrate) advance_position_integral(integral, offset, shift);
    for (int i = 0; i < 3; ++i) input[i] += shift[i];
  }
}

void PolicyController::act(const float* observation, const TrajectoryPoint& reference, float action[4]) {
  write_tracking_input(observation, static_cast<int>(input_.size()), reference, clip_, integral_, shift_, input_.data());
  const auto out = actor_.forward(input_, workspace_);
  for (int i = 0; i < 4; ++i) action[i] = out(i, 0);
}

}  // namespace rotorlab
