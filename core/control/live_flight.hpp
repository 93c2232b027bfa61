#pragma once
// Drones flying the policy live toward a setpoint someone moves (the page's "fly it
// yourself", issue 29): each drone holds the setpoint plus its own place in a square
// formation, fed exactly as the tracker feeds the policy (write_tracking_input: the
// clipped offsets to its reference, integral action on the offset, held while the centre
// moves so the lag of a move does not wind it up), one batched forward
// pass for all of them per control step, in the tracker's MDP (tracking_mdp: same model,
// observation noise and rotor delay as training). The formation's centre moves toward the
// setpoint at kLiveSetpointSpeed at most, speeding up and slowing down at
// kLiveSetpointAcceleration, and is fed as a moving reference (position and
// velocity), so a click across the grid is a path the drones can follow, not a step
// that leaves every drone a metre from its reference. A policy trained to hold a point
// lags a reference moving at 1 m/s by tens of centimetres; at 0.5 m/s it follows within
// centimetres.
//
// A push acts for a few steps as the environment's disturbance: a gust (a world force) and
// a spin (a body torque), given as the velocity and angular velocity they add. Each pushed
// drone is followed until it recovers (back within kLiveRecoveredDistance of its
// reference, slower than kLiveRecoveredSpeed, for kLiveRecoveredSeconds) or is lost
// (lost_from, kLiveCrashDistance); a lost drone rests kLiveRestSeconds, then starts again
// level at its place. The last kLiveLogSteps steps of every drone are kept for the flight
// log. Everything is allocated at construction: advance() allocates nothing.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/control/policy_controller.hpp"
#include "core/mdp/environment.hpp"
#include "core/mdp/mdp_config.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/nn/mlp.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

constexpr int kMaxLiveDrones = 64;
constexpr double kMaxLiveSpacing = 0.5;       // m between neighbours in the formation
constexpr double kLiveSetpointLimit = 5.0;    // m per axis: farther is a mistake, not a place to fly
constexpr double kLiveSetpointSpeed = 0.5;    // m/s of the formation's centre toward the setpoint
constexpr double kLiveSetpointAcceleration = 1.0;  // m/s^2 it speeds up and slows down at
constexpr double kLiveCrashDistance = 1.0;    // m from its reference: the drone is lost
constexpr double kLiveRestSeconds = 1.0;      // a lost drone lies this long before it starts again
constexpr double kLiveRecoveredDistance = 0.1;  // m
constexpr double kLiveRecoveredSpeed = 0.3;     // m/s
constexpr double kLiveRecoveredSeconds = 0.5;
constexpr double kLiveUnsettledSeconds = 10.0;  // a push not recovered from by then is reported so
constexpr double kMaxPushSpeed = 5.0;          // m/s added by one push
constexpr double kMaxPushSpin = 60.0;          // rad/s added by one push
constexpr double kMaxPushSeconds = 1.0;
constexpr int kLiveLogSteps = 1000;  // the flight log: the last 10 s at 100 Hz

// Values a log sample holds per drone: position (3), orientation w x y z (4), rotor
// speeds (4, RPM), reference (3).
constexpr int kLiveLogValues = 14;

enum class PushState { none, pushed, recovered, fell, unsettled };

struct PushOutcome {
  PushState state = PushState::none;
  double peak_error_m = 0;  // farthest from its reference since the push began
  double seconds = 0;       // from the push to its outcome (or until now, while pushed)
};

class LiveFlight {
 public:
  // `actor` is referred to, not copied: a policy that trains on flies on as it changes.
  // Throws std::invalid_argument naming a bad drone count or spacing.
  LiveFlight(const QuadrotorModel& model, const MdpConfig& mdp, const nn::Mlp<float>& actor, int drones,
             double spacing_m, uint64_t seed);

  int drones() const { return static_cast<int>(envs_.size()); }
  double time() const { return steps_ * dt_; }  // seconds flown
  double dt() const { return dt_; }

  // Where the formation's centre should go. Throws on a non-finite value or one beyond
  // kLiveSetpointLimit.
  void set_setpoint(const Eigen::Vector3d& position);
  const Eigen::Vector3d& setpoint() const { return setpoint_; }
  // Where the centre is on its way there, and how fast it moves.
  const Eigen::Vector3d& centre() const { return centre_; }
  const Eigen::Vector3d& centre_velocity() const { return centre_velocity_; }
  // The drone's own reference: the centre plus its place in the formation.
  Eigen::Vector3d reference(int drone) const;

  // Adds `velocity` (world, m/s) and `angular_velocity` (body, rad/s) to the drone over
  // `seconds` (at least one control step) as a constant force and torque. Throws on a bad
  // drone, non-finite values or values beyond kMaxPushSpeed, kMaxPushSpin, kMaxPushSeconds.
  void push(int drone, const Eigen::Vector3d& velocity, const Eigen::Vector3d& angular_velocity, double seconds);

  // Flies `steps` control steps.
  void advance(int steps);

  const QuadrotorState<float>& state(int drone) const { return envs_[static_cast<size_t>(drone)].state(); }
  // Lost and resting (drawn where it was lost).
  bool lost(int drone) const { return rest_[static_cast<size_t>(drone)] > 0; }
  double distance(int drone) const;  // m, to its reference
  const PushOutcome& push_outcome(int drone) const { return outcomes_[static_cast<size_t>(drone)]; }
  // What the policy was fed for the drone at the last step (write_tracking_input's column).
  const float* last_input(int drone) const { return inputs_.col(drone).data(); }
  // Drone i's observation noise is drawn from seed + i: it flies alike in any batch, and
  // its flight is that of a one-drone flight with that seed.
  uint64_t seed(int drone) const { return seed_ + static_cast<uint64_t>(drone); }

  // The flight log, oldest first: samples() steps of every drone, the time of sample k
  // (seconds flown) and its kLiveLogValues values.
  int samples() const { return logged_; }
  double sample_time(int k) const;
  const float* sample(int drone, int k) const;

 private:
  void restart(int drone);
  void follow_push(int drone);
  void record();

  QuadrotorModel model_;
  MdpConfig flight_;
  const nn::Mlp<float>& actor_;
  TrackingClip clip_;
  PositionIntegral integral_;
  double dt_;
  uint64_t seed_;
  std::vector<Environment> envs_;
  std::vector<Rng> rngs_;                  // seed(i)
  std::vector<Eigen::Vector3d> places_;    // formation offsets
  std::vector<Eigen::Vector3f> shifts_;    // integral action per drone
  std::vector<int> rest_;                  // steps left lying, 0 while flying
  std::vector<int> push_steps_;            // steps the push still acts
  std::vector<int> calm_steps_;            // steps in a row within the recovered bounds
  std::vector<int> pushed_at_;             // step the push began
  std::vector<PushOutcome> outcomes_;
  Eigen::Vector3d setpoint_ = Eigen::Vector3d::Zero(), centre_ = Eigen::Vector3d::Zero(),
                  centre_velocity_ = Eigen::Vector3d::Zero();
  int64_t steps_ = 0;
  Eigen::MatrixXf observations_, inputs_;  // actor dim x drones
  nn::MlpWorkspace<float> workspace_;
  std::vector<float> log_;                 // ring: kLiveLogSteps x drones x kLiveLogValues
  std::vector<double> log_time_;
  int log_head_ = 0, logged_ = 0;
};

}  // namespace rotorlab
