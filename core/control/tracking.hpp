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
#include "core/mdp/initial_state.hpp"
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

// The MDP a tracking flight runs (track, the live flight): no position box (the reference
// leaves the training box; a drone is judged lost by its distance to it), no episode end,
// no integral action in the environment (the controller integrates the offset to the
// reference instead) and the state on time, as the evaluation flies it (a recipe that
// trains a late state would otherwise fly at its largest delays).
MdpConfig tracking_mdp(const MdpConfig& mdp);

// A tracking flight's start: level in `orientation` (w x y z, normalised here) at rest at
// `position`, rotor speeds as `sample_episode_start` draws them, and its disturbance only
// when `disturbances` is set.
EpisodeStart level_start(const QuadrotorModel& model, const MdpConfig& flight, Rng& rng, const Eigen::Vector3d& position,
                         const Eigen::Vector4d& orientation, bool disturbances);

// A drone is lost once its state is not finite or it is farther than `crash_distance_m`
// from its reference.
bool lost_from(const QuadrotorState<float>& state, const Eigen::Vector3d& reference, double crash_distance_m);

TrackingResult track(const QuadrotorModel& model, const MdpConfig& mdp, const Trajectory& trajectory,
                     Controller& controller, const TrackingConditions& conditions);

}  // namespace rotorlab
