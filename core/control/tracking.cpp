#include "core/control/tracking.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/mdp/environment.hpp"

namespace rotorlab {

MdpConfig tracking_mdp(const MdpConfig& mdp) {
  MdpConfig flight = with_state_on_time(mdp);
  flight.position_limit = INFINITY;
  flight.episode_steps = INT_MAX;
  flight.position_integral_gain = 0;
  return flight;
}

EpisodeStart level_start(const QuadrotorModel& model, const MdpConfig& flight, Rng& rng, const Eigen::Vector3d& position,
                         const Eigen::Vector4d& orientation, bool disturbances) {
  EpisodeStart start = sample_episode_start(model, flight, rng);  // rotor speeds and the disturbance draw
  if (!disturbances) start.disturbance = {};
  auto& s = start.state;
  const Eigen::Vector4d q = orientation.normalized();
  s.set(s.position(), {float(position.x()), float(position.y()), float(position.z())});
  s.set(s.orientation(), {float(q[0]), float(q[1]), float(q[2]), float(q[3])});
  s.set(s.linear_velocity(), {0, 0, 0});
  s.set(s.angular_velocity(), {0, 0, 0});
  return start;
}

bool lost_from(const QuadrotorState<float>& state, const Eigen::Vector3d& reference, double crash_distance_m) {
  for (float x : state.values)
    if (!std::isfinite(x)) return true;
  const float* p = state.position();
  return !((Eigen::Vector3d(p[0], p[1], p[2]) - reference).norm() <= crash_distance_m);
}

TrackingResult track(const QuadrotorModel& model, const MdpConfig& mdp, const Trajectory& trajectory,
                     Controller& controller, const TrackingConditions& conditions) {
  if (!(conditions.settle_s >= 0) || !(conditions.crash_distance_m > 0))
    throw std::invalid_argument("tracking needs a settling time >= 0 and a positive crash distance");
  // A trajectory shorter than one control step is never flown: its error would read 0.
  const double duration = trajectory.duration();
  char why[160] = "";
  if (!(duration >= model.dt))
    std::snprintf(why, sizeof why, "the trajectory lasts %g s, less than one control step (%g s): there is nothing to fly",
                  duration, model.dt);
  else if (!(duration + conditions.settle_s <= kMaxFlightSeconds))
    std::snprintf(why, sizeof why, "the flight (%g s of trajectory and %g s of settling) is longer than the limit of %g s",
                  duration, conditions.settle_s, kMaxFlightSeconds);
  if (*why) throw std::invalid_argument(why);
  const MdpConfig flight = tracking_mdp(mdp);
  Environment env(model, flight);
  Rng rng(conditions.seed);

  const TrajectoryPoint first = trajectory.at(0);
  env.reset(level_start(model, flight, rng, first.position, conditions.initial_orientation, conditions.disturbances));
  controller.reset();

  const int settle = static_cast<int>(std::lround(conditions.settle_s / model.dt));
  const int steps = settle + static_cast<int>(std::lround(trajectory.duration() / model.dt));
  TrajectoryPoint hold;
  hold.position = first.position;
  TrackingResult result;
  result.samples.reserve(static_cast<size_t>(steps) + 1);
  const auto record = [&](double t, const Eigen::Vector3d& reference) {
    const QuadrotorState<float>& state = env.state();
    result.samples.push_back({t, Eigen::Map<const Eigen::Vector3f>(state.position()), reference.cast<float>(),
                              Eigen::Map<const Eigen::Vector4f>(state.orientation()),
                              Eigen::Map<const Eigen::Vector4f>(state.rpm())});
  };
  record(-settle * model.dt, hold.position);
  std::vector<float> observation(static_cast<size_t>(env.actor_observation_dim()));
  double squared = 0, squared_xy = 0;
  int counted = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = (k - settle) * model.dt;
    env.observe(observation.data(), nullptr, rng);
    float action[4];
    controller.act(observation.data(), t < 0 ? hold : trajectory.at(t), action);
    env.step(action, flight.reward.weights.target);

    const double next = t + model.dt;
    const Eigen::Vector3d reference = next < 0 ? hold.position : trajectory.at(next).position;
    const float* p = env.state().position();
    const Eigen::Vector3d position(p[0], p[1], p[2]);
    record(next, reference);
    const Eigen::Vector3d error = position - reference;
    if (lost_from(env.state(), reference, conditions.crash_distance_m)) {
      result.crashed = true;
      result.crash_time_s = next;
      result.rmse_m = result.rmse_xy_m = INFINITY;
      return result;
    }
    if (next > 1e-9) {
      squared += error.squaredNorm();
      squared_xy += error.head<2>().squaredNorm();
      ++counted;
    }
  }
  result.rmse_m = std::sqrt(squared / std::max(counted, 1));
  result.rmse_xy_m = std::sqrt(squared_xy / std::max(counted, 1));
  return result;
}

}  // namespace rotorlab
