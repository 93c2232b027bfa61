#pragma once
// The learned position controller flying a trajectory, as the paper does (reference §5):
// it was trained to hold the origin, so it is shown the drone relative to the moving
// reference, its position minus the reference position and its velocity minus the
// reference velocity, each clipped per axis to what training covered. Attitude, body
// rates and action history are passed through unchanged. A policy trained with integral
// action (position_integral.hpp) gets it here on the offset to the reference, so a
// steady lag or sag is integrated away as in training.
#include <Eigen/Core>

#include "core/control/controller.hpp"
#include "core/mdp/mdp_config.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/nn/mlp.hpp"

namespace rotorlab {

struct TrackingClip {
  double position_m;    // per axis
  double velocity_m_s;  // per axis
};

// What training covered: positions inside the termination box (|p_i| <= position_limit,
// 0.6 m; starts are within 0.2 m but every state an episode visits before termination is
// inside the box), velocities up to 2 m/s per axis (starts are within 1 m/s and the
// policy's own recoveries reach about twice that; the value the Crazyflie deployment of
// reference §6 uses).
TrackingClip training_clip(const MdpConfig& mdp);

// Replaces the position and velocity of an actor observation with the clipped offsets.
void write_tracking_offsets(float* observation, const TrajectoryPoint& reference, const TrackingClip& clip);

// The network's input for flying toward `reference`: the observation (`observation_dim`
// values) with the clipped offsets and, with integral action, the shift advanced by one
// control step on the unclipped offset (the limit bounds it, as the firmware's does) and
// added. One column of the policy's batch: the tracker's single drone, or a live flight's
// every drone, fed the same way. With `integrate` false the shift is added but held (a live
// flight holds it while its setpoint moves, so the lag of the move does not wind it up).
void write_tracking_input(const float* observation, int observation_dim, const TrajectoryPoint& reference,
                          const TrackingClip& clip, const PositionIntegral& integral, float shift[3], float* input,
                          bool integrate = true);

class PolicyController : public Controller {
 public:
  // `observation_dim` must be the actor's input size (the MDP's actor observation);
  // `integral` the one it trained with (position_integral(mdp, dt)).
  PolicyController(const nn::Mlp<float>& actor, int observation_dim, const TrackingClip& clip,
                   const PositionIntegral& integral = {});
  void reset() override { shift_[0] = shift_[1] = shift_[2] = 0; }
  void act(const float* observation, const TrajectoryPoint& reference, float action[4]) override;

 private:
  const nn::Mlp<float>& actor_;
  TrackingClip clip_;
  PositionIntegral integral_;
  float shift_[3] = {0, 0, 0};
  Eigen::MatrixXf input_;  // one column: the network's batch of one
  nn::MlpWorkspace<float> workspace_;
};

}  // namespace rotorlab
