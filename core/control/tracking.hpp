#pragma once
// Flying a trajectory with a controller in the simulator, the way the paper measures
// tracking (reference §5): the drone starts level at the trajectory's first point with
// the rotors at the training's initial speed, holds that point for a settling time, then
// the trajectory's clock starts; the error is the root mean square distance to the
// reference over the trajectory (four cycles of a figure eight), with and without z.
// Same model, observation noise and rotor delay as training (the MDP's switches); a
// drone farther than crash_distance_m from the reference, or with a non-finite state,
// has crashed and its errors are infinite.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/control/controller.hpp"
#include "core/control/trajectory.hpp"
#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

// A flight's samples are kept in memory (about 60 bytes per step); these bound what one
// command may ask for.
constexpr int kMaxFlights = 1000;
constexpr double kMaxFlightSeconds = 3600;

struct TrackingConditions {
  double settle_s = 2.0;        // hover at the first point before the trajectory starts
  double crash_distance_m = 2.0;  // the figure eight is 2 m wide: this far off, the drone is lost
  bool disturbances = false;    // sample the MDP's per-flight force and torque
  Eigen::Vector4d initial_orientation{1, 0, 0, 0};  // w x y z, body to world
  uint64_t seed = 1;            // observation noise (and disturbances)
};

struct TrackingSample {
  double time_s;  // trajectory time: negative while settling
  Eigen::Vector3f position, reference;
  Eigen::Vector4f orientation;  // w x y z, for drawing the flight
  Eigen::Vector4f rpm;
};

struct TrackingResult {
  std::vector<TrackingSample> samples;  // the start, then every step flown, settling included
  bool crashed = false;
  double crash_time_s = 0;  // trajectory time of the crash
  double rmse_m = 0, rmse_xy_m = 0;  // over the trajectory's duration; infinite after a crash
};

TrackingResult track(const QuadrotorModel& model, const MdpConfig& mdp, const Trajectory& trajectory,
                     Controller& controller, const TrackingConditions& conditions);

}  // namespace rotorlab
